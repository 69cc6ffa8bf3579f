"""transcribe(): real Whisper base on the committed fixtures, and bad input handled within bounds."""
import threading

import numpy as np
import pytest

from interaction.speech import SpeechError, SpeechSettings, Transcript, encode_wav, transcribe, warm_up
from interaction.speech.engines import get_recognizer
from interaction.speech.evaluate import canonical, edit_distance

# Clean neural-voice fixtures spanning motion, limbs, tools, places, rooms and v2 verbs.
SAMPLE = ["zh_00.wav", "zh_05.wav", "zh_07.wav", "zh_14.wav", "zh_19.wav", "zh_21.wav", "zh_27.wav"]


@pytest.fixture(scope="module")
def recognised(manifest, fixtures_dir):
    by_file = {m["file"]: m for m in manifest}
    return [(by_file[f], transcribe((fixtures_dir / f).read_bytes())) for f in SAMPLE]


def test_fixtures_are_recognised_and_correction_helps(recognised):
    raw_err = fixed_err = total = 0
    for item, tr in recognised:
        ref = canonical(item["text"])
        raw_err += edit_distance(ref, canonical(tr.raw))
        fixed_err += edit_distance(ref, canonical(tr.text))
        total += len(ref)
    assert fixed_err < raw_err
    assert fixed_err / total < 0.12
    exact = sum(canonical(tr.text) == canonical(item["text"]) for item, tr in recognised)
    assert exact >= len(recognised) - 2


def test_transcript_fields(recognised, fixture_audio):
    item, tr = recognised[0]
    assert isinstance(tr, Transcript)
    d = tr.to_json()
    assert set(d) >= {"text", "raw", "t0", "t1", "language", "confidence"}
    assert d["language"] == "zh" and 0.0 < d["confidence"] <= 1.0
    duration = fixture_audio(item["file"]).size / 16000
    assert 0.0 <= tr.t0 < tr.t1 <= duration + 0.01
    assert Transcript.from_json(d).text == tr.text


def test_times_follow_the_callers_clock(fixture_audio):
    x = np.concatenate([np.zeros(16000, np.float32), fixture_audio("zh_21.wav")])
    tr = transcribe(x, t_start=500.0)
    assert 500.9 < tr.t0 < tr.t1 < 500.0 + x.size / 16000 + 0.01
    assert tr.text.startswith("停")


@pytest.mark.parametrize("kind", ["silence", "white", "brown", "hum"])
def test_silence_and_noise_give_an_empty_transcript(kind):
    rng = np.random.default_rng(3)
    n = 3 * 16000
    x = {"silence": np.zeros(n),
         "white": 0.1 * rng.standard_normal(n),
         "brown": np.cumsum(rng.standard_normal(n)) / 300,
         "hum": 0.3 * np.sin(2 * np.pi * 50 * np.arange(n) / 16000)}[kind].astype(np.float32)
    tr = transcribe(encode_wav(np.clip(x, -1, 1)))
    assert tr.text == "" and tr.empty
    assert "no_speech" in tr.warnings
    assert tr.confidence == 0.0


def test_heavily_clipped_audio_is_flagged_and_withheld(fixture_audio):
    x = np.clip(fixture_audio("zh_03.wav") * 20, -1, 1)
    tr = transcribe(x)
    assert "clipped" in tr.warnings
    assert tr.text == ""


def test_mildly_clipped_audio_is_still_understood(fixture_audio):
    x = fixture_audio("zh_21.wav")
    x = np.clip(x / np.abs(x).max() * 1.15, -1, 1)
    tr = transcribe(x)
    assert tr.text.startswith("停")


def test_bad_bytes_raise_speech_error():
    for data, reason in [(b"", "empty"), (b"not audio" * 30, "unsupported_format")]:
        with pytest.raises(SpeechError) as e:
            transcribe(data)
        assert e.value.reason == reason
    with pytest.raises(SpeechError) as e:
        transcribe(np.zeros(16000 * 200, np.float32))
    assert e.value.reason == "too_long"


def test_the_model_is_shared_and_safe_across_threads(fixtures_dir):
    warm_up()
    assert get_recognizer() is get_recognizer()
    data = (fixtures_dir / "zh_34.wav").read_bytes()
    expected = transcribe(data).text
    results = []
    threads = [threading.Thread(target=lambda: results.append(transcribe(data).text)) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == [expected, expected]


def test_unknown_engine_and_missing_model_are_clear_errors(tmp_path):
    with pytest.raises(SpeechError) as e:
        get_recognizer(SpeechSettings(engine="vosk"))
    assert e.value.reason == "engine_unknown" and "faster-whisper" in e.value.message
    with pytest.raises(SpeechError) as e:
        get_recognizer(SpeechSettings(model_path=str(tmp_path)))
    assert e.value.reason == "model_missing"


def test_recognised_commands_have_the_expected_frames(recognised):
    language = pytest.importorskip("interaction.language")
    from interaction.speech.evaluate import frame

    ok = sum(frame(language.parse(tr.text).to_json()) == frame(item["command"]) for item, tr in recognised)
    assert ok >= len(recognised) - 2


def test_an_upload_longer_than_a_window_is_read_utterance_by_utterance(fixture_audio):
    gap = np.zeros(16000 * 15, np.float32)  # three commands spread over more than 30 s
    x = np.concatenate([fixture_audio("zh_21.wav"), gap, fixture_audio("zh_36.wav"), gap, fixture_audio("zh_34.wav")])
    assert x.size > 30 * 16000
    tr = transcribe(x)
    parts = tr.text.split("，")
    assert len(parts) == 3
    assert parts[0].startswith("停") and "图书馆" in parts[1] and parts[2].startswith("慢")
    assert tr.t0 < 1.0 and tr.t1 > 30.0
