"""robotsim: the MuJoCo-simulated integrated leg–arm hexapod (model, gaits, controller, executor).

``Robot`` runs spec/robot.md actions by physics; ``ActionRefused`` says why one will not start.
"""
import os

# MuJoCo picks its OpenGL backend when it is first imported; headless EGL unless told otherwise.
os.environ.setdefault("MUJOCO_GL", "egl")

from .executor import ActionRefused, Robot  # noqa: E402

__all__ = ["ActionRefused", "Robot"]
