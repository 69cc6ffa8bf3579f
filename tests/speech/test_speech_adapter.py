"""The second pass's decoder adapter: which file the settings pick, bad files, and the whole
data → train → load round trip on real espeak-ng clips (Whisper base's encoder, the torch decoder)."""
import json

import pytest
import torch

from interaction.speech import SpeechError, SpeechSettings
from interaction.speech import adapt
from interaction.speech.decoder import WhisperDecoder
from interaction.speech.engines import get_recognizer
from interaction.speech.settings import MODELS_DIR


def test_settings_pick_the_shipped_adapter_only_for_the_bundled_model(tmp_path):
    shipped = MODELS_DIR / "decoder-adapter.pt"
    assert shipped.is_file() and shipped.stat().st_size < 20 * 1024 * 1024
    assert SpeechSettings().adapter_file() == shipped
    assert SpeechSettings(model_path=str(tmp_path)).adapter_file() is None   # another model: no adapter
    assert SpeechSettings(adapter="0").adapter_file() is None
    with pytest.raises(SpeechError) as err:
        SpeechSettings(adapter=str(tmp_path / "missing.pt")).adapter_file()
    assert err.value.reason == "model_missing"


@pytest.fixture(scope="module")
def engine():
    return get_recognizer(SpeechSettings(adapter="0"))


def test_a_file_that_is_no_adapter_is_a_clear_error(tmp_path, engine):
    junk = tmp_path / "junk.pt"
    junk.write_bytes(b"\x00not a torch file")
    foreign = tmp_path / "foreign.pt"
    torch.save({"format": "hexcommand-decoder-lora-1", "rank": 2, "alpha": 2.0, "targets": ["attention/linear_0"],
                "meta": {}, "a": [torch.zeros(2, 7)] * 6, "b": [torch.zeros(512, 2)] * 6}, foreign)
    for path in (junk, foreign):
        with pytest.raises(SpeechError) as err:
            WhisperDecoder(engine.model_path, adapter=path)
        assert err.value.reason == "model_corrupt" and path.name in str(err.value)


def test_the_shipped_adapter_updates_only_its_projections(engine):
    from interaction.speech.decoder import get_decoder

    base = get_decoder(engine.model_path)
    adapted = get_decoder(engine.model_path, MODELS_DIR / "decoder-adapter.pt")
    changed = {name for b, a in zip(base.layers, adapted.layers) for name in b if not torch.equal(b[name], a[name])}
    assert changed == {t + "/weight" for t in adapt.TARGETS}
    assert torch.equal(base.embed, adapted.embed)


def test_training_texts_leave_out_everything_the_evaluation_voices():
    from interaction.language.corpus import read_corpus

    texts = set(adapt.training_texts())
    spec = {json.loads(line)["text"] for line in adapt.SPEC.read_text(encoding="utf-8").splitlines() if line.strip()}
    assert len(texts) > 1000
    assert not texts & spec
    assert not texts & {r["text"] for split in ("dev", "test") for r in read_corpus(split)}


def test_data_train_and_load_round_trip(tmp_path, monkeypatch):
    work = tmp_path / "work"
    adapt.make_data(n_espeak=4, seed=3, out=work)
    rows = [json.loads(line) for line in (work / "manifest.jsonl").read_text(encoding="utf-8").splitlines()]
    assert [r["voice"] for r in rows] == ["espeak"] * 4
    assert all((work / "enc" / f"{r['file']}.npy").exists() for r in rows)
    first = adapt.train(seed=1, epochs=3, batch=2, work=work, out=tmp_path / "a.pt")
    again = adapt.train(seed=1, epochs=3, batch=2, work=work, out=tmp_path / "b.pt")
    # Training lowers the loss on what it sees, and the same seed gives the same adapter.
    assert first[-1]["loss"] < first[1]["loss"]
    assert first == again
    a, b = (torch.load(tmp_path / n, weights_only=True) for n in ("a.pt", "b.pt"))
    assert all(torch.equal(x, y) for x, y in zip(a["a"] + a["b"], b["a"] + b["b"]))
    assert a["meta"]["clips"] == 4 and a["meta"]["seed"] == 1
    # The file plugs in through the setting and changes the second pass's decoder.
    monkeypatch.setenv("HEX_ASR_ADAPTER", str(tmp_path / "a.pt"))
    from interaction.speech.constrained import command_search

    s = SpeechSettings.from_env()
    search = command_search(get_recognizer(s), s)
    assert search.decoder.adapter == tmp_path / "a.pt"
    assert not torch.equal(search.decoder.layers[0]["attention/linear_1/weight"],
                           search.base_decoder.layers[0]["attention/linear_1/weight"])
