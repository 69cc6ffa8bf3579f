from django.core.management.base import BaseCommand, CommandError


class Command(BaseCommand):
    help = "Load and check the default world (maps, places, objects, roads) from planning/world/data."

    def add_arguments(self, parser):
        parser.add_argument("--path", default=None, help="another world data folder or file")

    def handle(self, path, **opts):
        from planning.world import load_world, load_places

        try:
            world = load_world(path) if path else load_world()
        except Exception as exc:
            raise CommandError(f"world data is invalid: {exc}") from exc
        places = load_places()
        floors = getattr(world, "floors", {}) or {}
        objects = getattr(world, "objects", []) or []
        self.stdout.write(f"world: {len(floors)} floors, {len(places)} places, {len(objects)} objects")
