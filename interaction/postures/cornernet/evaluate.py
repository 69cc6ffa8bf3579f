"""``eval --backend cornernet``: Table 10 + confusion + box AP@0.5 on the synthetic test split,
and the hands-dataset test split (hands found, finger counts -> postures)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from interaction.postures import evaluate
from interaction.postures.cornernet.detector import CornerNetDetector


def _detect_fn(det: CornerNetDetector, min_score: float):
    from PIL import Image

    return lambda p: det.detect(np.asarray(Image.open(p).convert("RGB")), min_score=min_score)


def run(config: str, synth_dir: Path, min_score: float = 0.05, refine: bool = True, log=print) -> dict:
    det = CornerNetDetector.load(config, refine=refine)
    log(f"cornernet {config}: {det.model.meta}")
    log(f"crop classifier: {det.refiner.meta if det.refiner else 'off (classes from the corner heatmaps)'}")
    res = {}
    if (Path(synth_dir) / "test.jsonl").exists():
        res["synthetic"] = evaluate.eval_images(evaluate.synthetic_image_items(Path(synth_dir)),
                                                _detect_fn(det, min_score), f"synthetic test split (cornernet {config})", log)
    res["hands"] = evaluate.eval_hands_dataset(_detect_fn(det, min_score), log)
    return res
