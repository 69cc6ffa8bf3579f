"""Shared test set-up: keep numeric libraries to one thread so the suite fits two cores."""
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")
os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("DJANGO_SETTINGS_MODULE", "hexweb.settings")
