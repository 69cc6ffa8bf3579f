from django.apps import AppConfig


class HexwebConfig(AppConfig):
    name = "hexweb"
    verbose_name = "HexCommand host"
    default_auto_field = "django.db.models.BigAutoField"
