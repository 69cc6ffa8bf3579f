from django.core.management.base import BaseCommand, CommandError

from hexweb.models import Robot


class Command(BaseCommand):
    help = "Register a robot (or give an existing one a new token) and print its token once."

    def add_arguments(self, parser):
        parser.add_argument("robot_id")
        parser.add_argument("--name", default="")

    def handle(self, robot_id, name, **opts):
        from django.utils.text import slugify

        if slugify(robot_id) != robot_id:
            raise CommandError(f"robot ids are slugs (letters, digits, - and _): {robot_id!r}")
        robot, created = Robot.objects.get_or_create(pk=robot_id, defaults={"name": name})
        token = robot.set_token()
        robot.save()
        self.stderr.write(f"{'registered' if created else 'new token for'} robot {robot_id}")
        self.stdout.write(token)
