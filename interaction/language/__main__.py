"""Command line: ``python -m interaction.language parse|train|eval ...``."""
from __future__ import annotations

import argparse
import json
import sys


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m interaction.language",
                                 description="Chinese robot instruction → Command JSON")
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("parse", help="print the Command JSON of TEXT (or of each stdin line)")
    p.add_argument("text", nargs="?", help="the instruction")
    p.add_argument("--jsonl", action="store_true", help="read lines from stdin, write one JSON line each")
    p.add_argument("--brackets", action="store_true", help="also print the paper's bracket notation")
    p.add_argument("--debug", action="store_true", help="print the whole Utterance (spans, clauses)")
    t = sub.add_parser("train", help="train the CRF layers and the relation SVM (deterministic)")
    t.add_argument("--corpus", default=None, help="corpus folder (default: data/corpus)")
    t.add_argument("--out", default=None, help="model folder (default: models/)")
    e = sub.add_parser("eval", help="per-layer P/R/F1 and frame accuracy on a corpus split")
    e.add_argument("--split", default="test", choices=["train", "dev", "test", "heldout"])
    e.add_argument("--heldout", action="store_true",
                   help="frame accuracy on the hand-written held-out set next to the test split")
    e.add_argument("--models", default=None, help="model folder (default: models/)")
    g = sub.add_parser("corpus", help="regenerate the annotated corpus files from templates + lexicon")
    g.add_argument("--out", default=None)
    args = ap.parse_args(argv)

    if args.cmd == "parse":
        from .pipeline import default_language
        lang = default_language()
        if args.jsonl:
            out = sys.stdout
            for line in sys.stdin:
                out.write(json.dumps(lang.parse(line.rstrip("\r\n")).to_json(), ensure_ascii=False) + "\n")
                out.flush()
            return 0
        if args.text is None:
            ap.error("parse needs TEXT or --jsonl")
        if args.debug:
            print(json.dumps(lang(args.text).to_json(), ensure_ascii=False, indent=1))
            return 0
        cmd = lang.parse(args.text)
        print(json.dumps(cmd.to_json(), ensure_ascii=False))
        if args.brackets:
            print(cmd.to_brackets())
        return 0
    if args.cmd == "train":
        from .train import train_all
        train_all(args.corpus, args.out)
        return 0
    if args.cmd == "eval":
        from .evaluate import main as eval_main
        return eval_main("heldout" if args.heldout else args.split, args.models)
    if args.cmd == "corpus":
        from .corpus import write_corpus
        write_corpus(args.out)
        return 0
    return 2


if __name__ == "__main__":
    sys.exit(main())
