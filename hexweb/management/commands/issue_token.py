from django.core.management.base import BaseCommand

from hexweb.models import ApiToken


class Command(BaseCommand):
    help = "Issue an API token (for 'Authorization: Token …') and print it once."

    def add_arguments(self, parser):
        parser.add_argument("name")

    def handle(self, name, **opts):
        _, token = ApiToken.issue(name)
        self.stderr.write(f"API token {name!r} issued")
        self.stdout.write(token)
