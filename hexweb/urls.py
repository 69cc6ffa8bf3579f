from django.contrib.auth import views as auth_views
from django.urls import path

from . import api, views

urlpatterns = [
    path("", views.console, name="console"),
    path("login/", auth_views.LoginView.as_view(template_name="login.html"), name="login"),
    path("logout/", auth_views.LogoutView.as_view(), name="logout"),
    path("api/health", api.health),
    path("api/openapi.json", api.openapi),
    path("api/commands", api.commands),
    path("api/commands/<int:iid>", api.command_detail),
    path("api/robots", api.robots),
    path("api/robots/<str:robot_id>", api.robot_detail),
    path("api/robots/<str:robot_id>/stop", api.robot_stop),
    path("api/speech", api.speech),
    path("api/postures", api.postures),
    path("api/parse", api.parse_text),
    path("api/world", api.world),
    path("api/blockages", api.blockages),
    path("api/blockages/<int:bid>", api.blockage_detail),
]

handler404 = "hexweb.views.not_found"
handler500 = "hexweb.views.server_error"
