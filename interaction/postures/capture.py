"""User captures: labelled webcam frames saved into a dataset folder that ``train`` reads.

Layout (one folder per posture id, one JPEG per frame, an index line per frame)::

    DATASET/
      index.jsonl            {"file": "Stop/20260101T120000_000001.jpg", "posture": "Stop", "hand": "right"|null, "t": ...}
      Stop/20260101T120000_000001.jpg
      1Left/...
"""
from __future__ import annotations

import io
import json
import os
import threading
import time
from pathlib import Path
from typing import Iterator, Optional

from PIL import Image

from interaction.postures import vocab
from interaction.postures.errors import PostureError
from interaction.postures.image import decode_frame

INDEX_FILE = "index.jsonl"
_lock = threading.Lock()
_counter = [0]


def save_labelled_frame(dataset_dir, posture: str, jpeg_bytes: bytes, hand: Optional[str] = None) -> Path:
    """Validate one encoded frame and store it under ``dataset_dir/<posture>/``; returns its path.

    Raises PostureError for an unknown posture id, a bad ``hand`` or a frame that does not decode.
    Frames that are not JPEG (or are huge) are re-encoded as JPEG at working size.
    """
    if posture not in vocab.INDEX:
        raise PostureError(f"unknown posture id {posture!r}")
    if hand not in (None, "left", "right"):
        raise PostureError(f"hand must be 'left', 'right' or None, not {hand!r}")
    frame = decode_frame(jpeg_bytes)
    data = jpeg_bytes
    if frame.scale != 1.0 or not bytes(jpeg_bytes[:3]) == b"\xff\xd8\xff":
        buf = io.BytesIO()
        Image.fromarray(frame.rgb).save(buf, "JPEG", quality=92)
        data = buf.getvalue()
    root = Path(dataset_dir)
    folder = root / posture
    folder.mkdir(parents=True, exist_ok=True)
    with _lock:
        _counter[0] += 1
        name = time.strftime("%Y%m%dT%H%M%S", time.gmtime()) + f"_{os.getpid()}_{_counter[0]:06d}.jpg"
        path = folder / name
        tmp = path.with_suffix(".part")
        tmp.write_bytes(data)
        tmp.replace(path)
        line = {"file": f"{posture}/{name}", "posture": posture, "hand": hand, "t": round(time.time(), 3)}
        with open(root / INDEX_FILE, "a", encoding="utf-8") as f:
            f.write(json.dumps(line) + "\n")
    return path


def read_dataset(dataset_dir) -> Iterator[dict]:
    """The frames of a capture dataset: dicts with ``path``, ``posture``, ``hand``. Frames whose
    file is missing are skipped; lines naming an unknown posture raise PostureError."""
    root = Path(dataset_dir)
    index = root / INDEX_FILE
    if not index.exists():
        raise PostureError(f"{root} is not a capture dataset (no {INDEX_FILE})")
    with open(index, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            line = line.strip()
            if not line:
                continue
            try:
                rec = json.loads(line)
            except json.JSONDecodeError:
                raise PostureError(f"{index}:{n}: not JSON") from None
            if rec.get("posture") not in vocab.INDEX:
                raise PostureError(f"{index}:{n}: unknown posture {rec.get('posture')!r}")
            p = root / rec["file"]
            if p.exists():
                yield {"path": p, "posture": rec["posture"], "hand": rec.get("hand")}
