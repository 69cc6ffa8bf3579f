"""Posture detection speed per 640x480 frame on 2 cores, per backend and config.

    python bench/postures.py [--frames 60] [--warmup 5]

Each backend runs in its own process (so peak memory is its own) over the same frames:
hands-dataset test photos and synthetic test images, upscaled to 640x480 and JPEG-encoded,
through the public ``detect(bytes)`` (decode + detector). The baseline, measured in the same
run, is the frame decode alone. Targets: landmarks <= 40 ms, cornernet cpu <= 150 ms. The
landmarks backend is timed with MediaPipe's full hand model (the default) and its lite one
(``HEX_POSTURE_LANDMARKS_COMPLEXITY=0``), and with MediaPipe's networks on one thread
(``HEX_POSTURE_LANDMARKS_THREADS=1``, MediaPipe's own default) against the default, which
gives them the two cores; and on frames with no hand in them (a room with a person, from the
synthetic generator), where a frame is read a second time zoomed out
(``HEX_POSTURE_LANDMARKS_ZOOM_OUT``), against that second reading turned off (on the mixed
frames too: MediaPipe finds few hands in the flat-shaded synthetic renders, so most of those
are read twice). "read twice" times the cornernet backend with
``HEX_POSTURE_CORNERNET_REREAD=1`` (each kept box read again around the box head's box).
The ``paper`` config has no shipped weights (it does not train on this machine); it is timed
with random weights, which costs the same.
"""
from __future__ import annotations

import argparse
import io
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

RUNS = [("decode only (baseline)", "decode", None), ("landmarks", "landmarks", "full"),
        ("landmarks, 1 MediaPipe thread", "landmarks", "full-1thread"), ("landmarks, lite hand model", "landmarks", "lite"),
        ("landmarks, zoom-out off", "landmarks", "full-nozoom"),
        ("landmarks, no hand in the frame", "landmarks", "full-empty"),
        ("landmarks, no hand, zoom-out off", "landmarks", "full-empty-nozoom"),
        ("cornernet cpu", "cornernet", "cpu"), ("cornernet cpu, boxes read twice", "cornernet", "cpu-twice"),
        ("cornernet paper (random weights)", "cornernet", "paper")]
TARGET_MS = {"landmarks": 40.0, "landmarks, lite hand model": 40.0, "cornernet cpu": 150.0}


def frames(n: int) -> list[bytes]:
    from PIL import Image

    from interaction.postures import realdata

    paths = [p.path for p in realdata.hands_dataset("test")[: n // 2]]
    synth = ROOT / "var" / "postures" / "synth" / "test.jsonl"
    if synth.exists():
        rows = [json.loads(x) for x in synth.read_text().splitlines()]
        paths += [synth.parent / r["file"] for r in rows[:: max(1, len(rows) // (n - len(paths)))]]
    out = []
    for p in paths[:n]:
        b = io.BytesIO()
        Image.open(p).convert("RGB").resize((640, 480), Image.BILINEAR).save(b, "JPEG", quality=90)
        out.append(b.getvalue())
    return out


def empty_frames(n: int) -> list[bytes]:
    """``n`` 640x480 JPEG frames of the generator's rooms with a person and no hand."""
    import numpy as np
    from PIL import Image

    from interaction.postures import synth

    rng = np.random.default_rng(0)
    out = []
    for i in range(n):
        img = synth.background(synth.SCENES[i % len(synth.SCENES)], 640, 480, rng)
        synth._person(img, rng, synth.SKIN[rng.integers(len(synth.SKIN))], rng.uniform(10, 240, 3))
        b = io.BytesIO()
        Image.fromarray(img).save(b, "JPEG", quality=90)
        out.append(b.getvalue())
    return out


def run_one(kind: str, config: str | None, n: int, warmup: int) -> dict:
    import numpy as np
    import torch

    torch.set_num_threads(2)
    from interaction.postures.image import decode_frame

    data = empty_frames(n) if config and "-empty" in config else frames(n)
    size_mb = None
    if kind == "decode":
        fn = decode_frame
    elif kind == "landmarks":
        from interaction.postures import detect
        from interaction.postures.keypoints import default_model_path

        import mediapipe

        fn = lambda b: detect(b, backend="landmarks")  # noqa: E731
        # the palm detector and hand landmark graphs of the model in use (lite or full)
        variant = "lite" if config == "lite" else "full"
        hand_models = Path(mediapipe.__file__).parent / "modules"
        size_mb = (default_model_path().stat().st_size
                   + sum(f.stat().st_size for f in hand_models.rglob(f"hand_landmark_{variant}.tflite"))
                   + sum(f.stat().st_size for f in hand_models.rglob(f"palm_detection_{variant}.tflite"))) / 1e6
    else:
        from interaction.postures.cornernet.detector import CornerNetDetector
        from interaction.postures.cornernet.model import CONFIGS, CornerNetSqueeze
        from interaction.postures.cornernet.train import model_path

        reread = config.endswith("-twice")
        config = config.removesuffix("-twice")
        path = model_path(config)
        if path.exists():
            det = CornerNetDetector.load(config, reread=reread)
            size_mb = path.stat().st_size / 1e6
            if det.refiner is not None:
                from interaction.postures.cornernet.refine import refiner_path

                size_mb += refiner_path().stat().st_size / 1e6
        else:
            det = CornerNetDetector(CornerNetSqueeze(CONFIGS[config]))
            size_mb = sum(p.numel() for p in det.model.parameters()) * 2 / 1e6
        fn = lambda b: det.detect(decode_frame(b).rgb)  # noqa: E731
    for b in data[:warmup]:
        fn(b)
    ms = []
    for b in data:
        t = time.perf_counter()
        fn(b)
        ms.append((time.perf_counter() - t) * 1000)
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return {"median_ms": float(np.median(ms)), "p95_ms": float(np.percentile(ms, 95)), "frames": len(ms),
            "peak_mb": peak_mb, "model_mb": size_mb}


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--frames", type=int, default=60)
    ap.add_argument("--warmup", type=int, default=5)
    ap.add_argument("--one", nargs=2, metavar=("KIND", "CONFIG"))
    a = ap.parse_args()
    if a.one:
        kind, config = a.one
        print(json.dumps(run_one(kind, None if config == "-" else config, a.frames, a.warmup)))
        return 0
    env = dict(os.environ, OMP_NUM_THREADS="2", PYTHONPATH=str(ROOT))
    results = {}
    for name, kind, config in RUNS:
        # the paper config takes seconds per frame on two cores: a few frames time it well enough
        n = min(a.frames, 8) if config == "paper" else a.frames
        run_env = env
        if kind == "landmarks":   # MediaPipe's full (the default) or lite hand landmark model
            run_env = dict(env, HEX_POSTURE_LANDMARKS_COMPLEXITY="0" if config == "lite" else "1",
                           HEX_POSTURE_LANDMARKS_THREADS="1" if config.endswith("-1thread") else "2",
                           HEX_POSTURE_LANDMARKS_ZOOM_OUT="0" if config.endswith("-nozoom") else "0.5")
        r = subprocess.run([sys.executable, __file__, "--frames", str(n), "--warmup", str(min(a.warmup, 2) if config == "paper" else a.warmup),
                            "--one", kind, config or "-"], capture_output=True, text=True, env=run_env, cwd=ROOT)
        if r.returncode != 0:
            print(f"{name}: failed\n{r.stderr[-1500:]}", file=sys.stderr)
            continue
        results[name] = json.loads(r.stdout.strip().splitlines()[-1])
    base = results.get("decode only (baseline)", {}).get("median_ms")
    lm = results.get("landmarks", {}).get("median_ms")   # the default (full) hand model
    print(f"posture detection per 640x480 JPEG frame, 2 threads, {a.frames} frames (paper config: 8)")
    print(f"{'backend':<34}{'median ms':>10}{'p95 ms':>9}{'fps':>7}{'peak MB':>9}{'model MB':>9}"
          f"{'x decode':>9}{'x landm.':>9}{'target':>9}")
    for name, r in results.items():
        fps = 1000 / r["median_ms"] if r["median_ms"] > 0 else float("inf")
        tgt = TARGET_MS.get(name)
        verdict = "" if tgt is None else ("ok" if r["median_ms"] <= tgt else "MISS") + f" {tgt:.0f}"
        model = "-" if r["model_mb"] is None else f"{r['model_mb']:.2f}"
        print(f"{name:<34}{r['median_ms']:>10.1f}{r['p95_ms']:>9.1f}{fps:>7.1f}{r['peak_mb']:>9.0f}{model:>9}"
              f"{r['median_ms'] / base if base else float('nan'):>9.1f}"
              f"{r['median_ms'] / lm if lm else float('nan'):>9.2f}{verdict:>9}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
