"""UtteranceSegmenter and SpeechStream: utterances cut out of a live stream with their times."""
import numpy as np
import pytest

from interaction.speech import SpeechError, SpeechStream, UtteranceSegmenter
from interaction.speech.vad import VadConfig, speech_spans

SR = 16000


def _sil(seconds):
    return np.zeros(int(seconds * SR), dtype=np.float32)


@pytest.fixture(scope="module")
def two_commands(fixture_audio):
    """1 s silence, command A, 1.5 s silence, command B, 1 s silence; and where A and B lie."""
    a, b = fixture_audio("zh_00.wav"), fixture_audio("zh_34.wav")
    x = np.concatenate([_sil(1.0), a, _sil(1.5), b, _sil(1.0)])
    return x, (1.0, 1.0 + a.size / SR), (2.5 + a.size / SR, 2.5 + (a.size + b.size) / SR)


def test_silence_and_white_noise_give_nothing():
    rng = np.random.default_rng(1)
    assert speech_spans(_sil(5)) == []
    assert speech_spans((0.2 * rng.standard_normal(5 * SR)).astype(np.float32)) == []


def test_two_commands_are_two_utterances_inside_their_spans(two_commands):
    x, (a0, a1), (b0, b1) = two_commands
    found = speech_spans(x)
    assert len(found) == 2
    for (audio, t0, t1), (lo, hi) in zip(found, [(a0, a1), (b0, b1)]):
        # Fixture WAVs carry 0.25 s of lead-in and tail; the voiced part lies inside.
        assert lo - 0.05 <= t0 < t1 <= hi + 0.05
        assert t1 - t0 > 0.4 * (hi - lo)
        assert audio.dtype == np.float32 and audio.size >= (t1 - t0) * SR


def test_chunked_feeding_matches_whole_signal_and_uses_callers_clock(two_commands):
    x, _, _ = two_commands
    whole = [(t0, t1) for _, t0, t1 in speech_spans(x)]
    seg = UtteranceSegmenter(sample_rate=16000)
    got, pos = [], 0
    for size in [333, 4096, 160, 777] * 1000:
        if pos >= x.size:
            break
        got += seg.feed(x[pos:pos + size], 1000.0 + pos / SR)
        pos += size
    got += seg.flush()
    assert [(round(t0 - 1000.0, 3), round(t1 - 1000.0, 3)) for _, t0, t1 in got] == \
        [(round(a, 3), round(b, 3)) for a, b in whole]


def test_flush_closes_an_open_utterance(fixture_audio):
    seg = UtteranceSegmenter()
    assert seg.feed(np.concatenate([_sil(0.5), fixture_audio("zh_21.wav")]), 0.0) == []
    assert seg.in_speech
    out = seg.flush()
    assert len(out) == 1 and not seg.in_speech


def test_long_speech_is_cut_at_the_cap(fixture_audio):
    x = np.tile(fixture_audio("zh_03.wav"), 6)
    cfg = VadConfig(max_utterance_s=4.0, end_silence_s=5.0)
    found = speech_spans(x, cfg)
    assert len(found) >= 2
    assert all(t1 - t0 <= 4.0 + 0.2 for _, t0, t1 in found)  # checked per voiced frame


def test_noisy_speech_is_still_found(two_commands):
    x, (a0, a1), _ = two_commands
    rng = np.random.default_rng(2)
    speech_power = np.mean(x[int(a0 * SR):int(a1 * SR)] ** 2)
    noisy = x + np.sqrt(speech_power / 10 ** 1.5) * rng.standard_normal(x.size).astype(np.float32)  # 15 dB
    assert len(speech_spans(noisy.astype(np.float32))) == 2


def test_only_16k_is_accepted():
    with pytest.raises(ValueError):
        UtteranceSegmenter(sample_rate=8000)


def test_webm_stream_in_pieces_gives_the_same_utterances_as_pcm(two_commands, encoder):
    x, _, _ = two_commands
    webm = encoder(x, "webm", "libopus")
    stream = SpeechStream("audio/webm;codecs=opus", t_origin=50.0)
    got = []
    for i in range(0, len(webm), 1500):  # MediaRecorder-sized pieces, header only in the first
        got += stream.feed(webm[i:i + 1500])
    got += stream.close()
    pcm = SpeechStream("pcm_s16le;rate=16000", t_origin=50.0)
    raw = (x * 32767).astype("<i2").tobytes()
    ref = []
    for i in range(0, len(raw), 3001):  # odd sizes: half samples carried over
        ref += pcm.feed(raw[i:i + 3001])
    ref += pcm.close()
    assert len(got) == len(ref) == 2
    for (_, g0, g1), (_, r0, r1) in zip(got, ref):
        assert abs(g0 - r0) < 0.06 and abs(g1 - r1) < 0.06
        assert g0 > 50.0
    assert abs(stream.seconds - x.size / SR) < 0.05


def test_garbage_stream_raises_speech_error():
    stream = SpeechStream("webm")
    with pytest.raises(SpeechError) as e:
        for _ in range(50):
            stream.feed(bytes(range(256)) * 8)
        stream.close()
        stream.feed(b"x")
    assert e.value.reason in ("undecodable", "no_audio_stream")
