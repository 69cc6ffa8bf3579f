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


def run(config: str, synth_dir: Path, min_score: float = 0.05, refine: bool = True, split: str = "test",
        refiner_file=None, real: bool = True, reread: bool = False, log=print) -> dict:
    """The report on ``split`` of the synthetic set (``val`` to compare candidate models without
    touching the test split) and, with ``real``, the hands-dataset test split; ``refiner_file``
    scores a crop classifier other than the shipped one behind the same corner network; ``reread``
    reads each box twice (``CornerNetDetector``)."""
    det = CornerNetDetector.load(config, refine=refine, refiner_file=refiner_file, reread=reread)
    log(f"cornernet {config}: {det.model.meta}")
    log(f"crop classifier: {(refiner_file or 'shipped') if det.refiner else 'off'}: "
        f"{det.refiner.meta if det.refiner else '(classes from the corner heatmaps)'}"
        f"{', each box read twice' if det.refiner and reread else ''}")
    res = {}
    if (Path(synth_dir) / f"{split}.jsonl").exists():
        res["synthetic"] = evaluate.eval_images(evaluate.synthetic_image_items(Path(synth_dir), split),
                                                _detect_fn(det, min_score),
                                                f"synthetic {split} split (cornernet {config})", log)
    else:
        log(f"no {split} split in {synth_dir}: run `python -m interaction.postures generate`")
    if real:
        res["hands"] = evaluate.eval_hands_dataset(_detect_fn(det, min_score), log)
    return res
