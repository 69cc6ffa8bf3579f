"""robotsim: the MuJoCo-simulated integrated leg–arm hexapod (model, gaits, controller, executor).

``Robot`` runs spec/robot.md actions by physics; ``ActionRefused`` says why one will not start.
They are imported on first use, so ``python -m robotsim.<module>`` runs each module cleanly.
"""
import os

# MuJoCo picks its OpenGL backend when it is first imported; headless EGL unless told otherwise.
os.environ.setdefault("MUJOCO_GL", "egl")

__all__ = ["ActionRefused", "Robot"]


def __getattr__(name):
    if name in __all__:
        from . import executor
        return getattr(executor, name)
    raise AttributeError(f"module 'robotsim' has no attribute {name!r}")
