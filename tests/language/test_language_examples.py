"""Every field right on shared/spec/examples.jsonl, comparing the whole Command JSON."""
import json
from pathlib import Path

import jsonschema
import pytest

from interaction.language import parse

SPEC = Path("/work/shared/spec")
EXAMPLES = [json.loads(line) for line in (SPEC / "examples.jsonl").read_text(encoding="utf-8").splitlines()
            if line.strip()]
SCHEMA = json.loads((SPEC / "commands.schema.json").read_text(encoding="utf-8"))


@pytest.mark.parametrize("want", EXAMPLES, ids=[e["text"] or "<empty>" for e in EXAMPLES])
def test_example_parses_exactly(want):
    got = parse(want["text"]).to_json()
    assert got == want


@pytest.mark.parametrize("want", EXAMPLES, ids=[e["text"] or "<empty>" for e in EXAMPLES])
def test_output_matches_schema(want):
    jsonschema.validate(parse(want["text"]).to_json(), SCHEMA)
