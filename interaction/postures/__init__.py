"""Hand posture recognition (paper sections 3 and 5.1): camera frames -> PostureDetection[]
-> Command, over two backends (``landmarks``: MediaPipe Hands + keypoint classifier, the
default; ``cornernet``: CornerNet-Squeeze in plain PyTorch). See shared/spec/postures.md."""
from interaction.postures.commands import INTENTIONS, posture_command, posture_direction
from interaction.postures.detection import PostureDetection
from interaction.postures.detector import detect, get_detector
from interaction.postures.errors import PostureError
from interaction.postures.follow import follow_target
from interaction.postures.stable import StableFilter
from interaction.postures.vocab import POSTURES

__all__ = ["detect", "get_detector", "PostureDetection", "posture_command", "posture_direction",
           "StableFilter", "PostureError", "follow_target", "INTENTIONS", "POSTURES"]
