"""Frame decoding with bounded memory: bytes (JPEG/PNG) or an RGB array -> RGB uint8 array.

Large JPEGs are decoded at a reduced scale by the decoder itself (libjpeg DCT scaling), so a
10000x10000 photo never becomes a 300 MB buffer; other formats above the pixel limit are refused.
"""
from __future__ import annotations

import io
import re
import warnings
from dataclasses import dataclass

import numpy as np
from PIL import Image

from interaction.postures.errors import PostureError

MIN_SIDE = 16            # below this no hand can be seen; also keeps the detectors' resizes sane
WORK_MAX_SIDE = 1280     # frames are analysed at most this large; boxes are scaled back
MAX_ENCODED_BYTES = 40 * 1024 * 1024
MAX_DECODE_PIXELS = 40_000_000   # non-JPEG images larger than this are refused (no draft decode)
MAX_HEADER_PIXELS = 400_000_000  # a header claiming more than this is not a camera frame


@dataclass
class Frame:
    """A decoded frame: ``rgb`` (H, W, 3) uint8 at working size and ``scale``, the factor from
    working pixels back to the original frame's pixels; ``size`` is the original (w, h)."""
    rgb: np.ndarray
    scale: float
    size: tuple[int, int]


def _check_array(a: np.ndarray) -> np.ndarray:
    if not isinstance(a, np.ndarray):
        raise PostureError(f"frame must be bytes or a numpy array, not {type(a).__name__}")
    if a.ndim != 3 or a.shape[2] != 3:
        raise PostureError(f"frame array must be (H, W, 3) RGB, got shape {a.shape}")
    if a.dtype != np.uint8:
        raise PostureError(f"frame array must be uint8, got {a.dtype}")
    h, w = a.shape[:2]
    if min(h, w) < MIN_SIDE:
        raise PostureError(f"frame {w}x{h} is too small (min side {MIN_SIDE} px)")
    if h * w > MAX_HEADER_PIXELS:
        raise PostureError(f"frame {w}x{h} is too large")
    return a


def _resize_to_work(rgb: np.ndarray) -> tuple[np.ndarray, float]:
    h, w = rgb.shape[:2]
    side = max(h, w)
    if side <= WORK_MAX_SIDE:
        return np.ascontiguousarray(rgb), 1.0
    f = WORK_MAX_SIDE / side
    im = Image.fromarray(rgb).resize((max(1, round(w * f)), max(1, round(h * f))), Image.BILINEAR)
    return np.asarray(im), side / WORK_MAX_SIDE


def decode_frame(frame) -> Frame:
    """Decode ``frame`` (encoded JPEG/PNG bytes, or an (H, W, 3) RGB uint8 array).

    Raises PostureError with the reason for empty, truncated, corrupt, non-image, too small or
    too large input. Memory stays bounded by WORK_MAX_SIDE for JPEG and by MAX_DECODE_PIXELS
    otherwise.
    """
    if isinstance(frame, np.ndarray):
        a = _check_array(frame)
        rgb, scale = _resize_to_work(a)
        return Frame(rgb, scale, (a.shape[1], a.shape[0]))
    if isinstance(frame, (bytearray, memoryview)):
        frame = bytes(frame)
    if not isinstance(frame, bytes):
        raise PostureError(f"frame must be bytes or a numpy array, not {type(frame).__name__}")
    if len(frame) == 0:
        raise PostureError("empty frame (zero bytes)")
    if len(frame) > MAX_ENCODED_BYTES:
        raise PostureError(f"encoded frame of {len(frame)} bytes exceeds {MAX_ENCODED_BYTES}")
    try:
        with warnings.catch_warnings():
            # our own pixel limits below replace PIL's decompression-bomb warning
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            im = Image.open(io.BytesIO(frame))
    except Exception as e:  # PIL raises several types for unreadable headers
        # (PIL names the BytesIO object it read: an address, nothing the sender can use)
        why = re.sub(r"\s*<[^>]*>", "", str(e)).strip() or type(e).__name__
        raise PostureError(f"not a decodable image (JPEG, PNG, WEBP or BMP): {why}") from None
    if im.format not in ("JPEG", "PNG", "WEBP", "BMP"):
        raise PostureError(f"unsupported image format {im.format!r} (want JPEG or PNG)")
    w, h = im.size
    if min(w, h) < MIN_SIDE:
        raise PostureError(f"image {w}x{h} is too small (min side {MIN_SIDE} px)")
    if w * h > MAX_HEADER_PIXELS:
        raise PostureError(f"image {w}x{h} is too large")
    if im.format == "JPEG" and max(w, h) > WORK_MAX_SIDE:
        # DCT-domain downscale by 1/2, 1/4 or 1/8 while decoding: memory ~ the reduced image
        im.draft("RGB", (max(1, w * WORK_MAX_SIDE // max(w, h)), max(1, h * WORK_MAX_SIDE // max(w, h))))
    elif w * h > MAX_DECODE_PIXELS:
        raise PostureError(f"{im.format} image {w}x{h} is too large to decode (max {MAX_DECODE_PIXELS} px)")
    try:
        im = im.convert("RGB")
    except Exception as e:  # truncated or corrupt data surfaces here
        raise PostureError(f"corrupt or truncated image: {e}") from None
    rgb = np.asarray(im)
    scale0 = w / rgb.shape[1]
    rgb, scale = _resize_to_work(rgb)
    return Frame(rgb, scale0 * scale, (w, h))
