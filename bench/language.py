"""Benchmark of interaction.language: latency, throughput, memory and frame accuracy.

Rows: the full cascade; the cascade with each learned layer removed (ablation);
the rule floor alone; the jieba-plus-keyword baseline. Frame accuracy is on the
pattern-disjoint test split of the corpus. Latency is per instruction, warm,
one thread. Run: ``python bench/language.py [--n 600]``.
"""
from __future__ import annotations

import argparse
import gc
import os
import statistics
import sys
import time
import tracemalloc
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from interaction.language.baseline import KeywordBaseline  # noqa: E402
from interaction.language.corpus import read_corpus  # noqa: E402
from interaction.language.pipeline import Language  # noqa: E402

CONFIGS = [
    ("cascade (l1+l2+l3+svm)", ("l1", "l2", "l3", "svm")),
    ("  without layer 1 CRF", ("l2", "l3", "svm")),
    ("  without layer 2 CRF", ("l1", "l3", "svm")),
    ("  without layer 3 CRF", ("l1", "l2", "svm")),
    ("  without relation SVM", ("l1", "l2", "l3")),
    ("rule floor only (no learning)", ()),
]
BAD = ["", "   ", "hello robot, go forward", "1234567890", "😀🤖👋", "\x00\x01\x02\x1b[31m",
       "向前走" * 3334]


def measure(name, parse, records, repeat=1):
    texts = [r["text"] for r in records]
    for t in texts[:20]:
        parse(t)                                         # warm
    lat = []
    ok = 0
    for _ in range(repeat):
        for r in records:
            t0 = time.perf_counter()
            cmd = parse(r["text"])
            lat.append((time.perf_counter() - t0) * 1000)
            ok += cmd.to_json() == r["command"]
    lat.sort()
    p95 = lat[int(0.95 * (len(lat) - 1))]
    total_s = sum(lat) / 1000
    return {"name": name, "median_ms": statistics.median(lat), "p95_ms": p95,
            "ips": len(lat) / total_s, "acc": ok / (len(records) * repeat)}


def build(factory):
    gc.collect()
    tracemalloc.start()
    obj = factory()
    warm = obj.parse if hasattr(obj, "parse") else obj
    warm("向前走5米")
    cur, _ = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return obj, cur / 2**20


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=600, help="test instructions to use")
    args = ap.parse_args()
    records = read_corpus("test")[:args.n]
    rows = []
    for name, layers in CONFIGS:
        lang, mem = build(lambda layers=layers: Language(layers=layers))
        row = measure(name, lang.parse, records)
        row["mem"] = mem
        rows.append(row)
    base, mem = build(KeywordBaseline)
    row = measure("jieba + keyword baseline", base.parse, records)
    row["mem"] = mem
    rows.append(row)

    print(f"interaction.language on {len(records)} test instructions (patterns unseen in training), "
          f"1 thread, warm, {os.cpu_count()} CPUs")
    print("MiB: Python memory allocated by building the pipeline (tracemalloc); the private jieba "
          "dictionary is ~90 of it")
    print(f"{'pipeline':32s} {'median ms':>9s} {'p95 ms':>7s} {'instr/s':>8s} {'MiB':>6s} {'frame acc':>9s}")
    for r in rows:
        print(f"{r['name']:32s} {r['median_ms']:9.2f} {r['p95_ms']:7.2f} {r['ips']:8.0f} {r['mem']:6.1f} "
              f"{r['acc']:9.3f}")
    full, b = rows[0], rows[-1]
    print(f"\ncascade vs baseline: frame accuracy {full['acc']:.3f} vs {b['acc']:.3f} "
          f"({full['acc'] / max(b['acc'], 1e-9):.1f}x); median latency ratio "
          f"{full['median_ms'] / b['median_ms']:.1f}x")
    lang = Language()
    lang.parse("向前走")
    worst = 0.0
    for t in BAD:
        t0 = time.perf_counter()
        cmd = lang.parse(t)
        worst = max(worst, (time.perf_counter() - t0) * 1000)
        assert cmd.error is not None, t[:20]
    print(f"bad input ({len(BAD)} kinds incl. 10,000 characters): error set on all, worst {worst:.2f} ms")
    import resource
    print(f"process max RSS {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MiB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
