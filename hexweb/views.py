"""Console pages (behind login) and JSON error pages for the API paths."""
from django.contrib.auth.decorators import login_required
from django.http import JsonResponse
from django.shortcuts import render
from django.views.decorators.csrf import ensure_csrf_cookie

from .models import Robot


@login_required
@ensure_csrf_cookie
def console(request):
    robots = list(Robot.objects.order_by("id").values_list("id", flat=True))
    return render(request, "console.html", {"robots": robots})


def not_found(request, exception=None):
    if request.path.startswith("/api/"):
        return JsonResponse({"error": f"no such endpoint: {request.path}"}, status=404)
    return render(request, "404.html", status=404)


def server_error(request):
    return JsonResponse({"error": "internal error"}, status=500)
