"""decode_audio: every accepted container and raw PCM to 16 kHz mono float32; bad input refused clearly."""
import io
import tracemalloc
import wave

import numpy as np
import pytest

from interaction.speech import SpeechError, SpeechSettings, decode_audio, encode_wav
from interaction.speech.audio import parse_format


def _wav(x: np.ndarray, rate: int = 16000, channels: int = 1) -> bytes:
    buf = io.BytesIO()
    with wave.open(buf, "wb") as w:
        w.setnchannels(channels)
        w.setsampwidth(2)
        w.setframerate(rate)
        w.writeframes((np.clip(x, -1, 1) * 32767).astype("<i2").tobytes())
    return buf.getvalue()


def test_fixture_wav_decodes_to_16k_mono_float32(fixtures_dir):
    x = decode_audio((fixtures_dir / "zh_00.wav").read_bytes())
    assert x.dtype == np.float32 and x.ndim == 1
    assert 1.0 < x.size / 16000 < 4.0
    assert 0.3 < np.abs(x).max() <= 1.0


@pytest.mark.parametrize("container,codec", [("webm", "libopus"), ("ogg", "libopus"), ("flac", "flac"),
                                             ("mp3", "libmp3lame")])
def test_containers_decode_to_the_same_signal(fixture_audio, encoder, container, codec):
    x = fixture_audio("zh_01.wav")
    y = decode_audio(encoder(x, container, codec))
    assert abs(y.size - x.size) < 0.08 * 16000
    n = min(x.size, y.size)
    # Lossy codecs shift phase a little; the envelopes must still agree closely.
    env = lambda s: np.convolve(np.abs(s[:n]), np.ones(400) / 400, mode="valid")
    assert np.corrcoef(env(x), env(y))[0, 1] > 0.95


def test_stereo_48k_wav_is_mixed_down_and_resampled():
    t = np.arange(48000) / 48000
    tone = 0.5 * np.sin(2 * np.pi * 440 * t)
    stereo = np.stack([tone, tone], axis=1).reshape(-1)
    y = decode_audio(_wav(stereo, rate=48000, channels=2))
    assert y.size == 16000
    assert abs(np.abs(y).max() - 0.5) < 0.02


def test_raw_pcm_needs_its_format_and_is_resampled():
    pcm = (0.25 * np.sin(np.linspace(0, 400, 48000)) * 32767).astype("<i2").tobytes()
    y = decode_audio(pcm, "pcm_s16le;rate=48000")
    assert y.size == 16000
    y = decode_audio(pcm, "audio/L16;rate=16000".replace("L16", "l16"))
    assert y.size == 48000
    with pytest.raises(SpeechError) as e:
        decode_audio(pcm)
    assert e.value.reason == "unsupported_format"


def test_format_names_mime_types_and_extensions():
    assert parse_format("audio/webm;codecs=opus").container == "matroska"
    assert parse_format(".flac").container == "flac"
    assert parse_format("audio/ogg").container == "ogg"
    f = parse_format("pcm_f32le;rate=44100;channels=2")
    assert (f.pcm_dtype, f.rate, f.channels) == ("<f4", 44100, 2)
    with pytest.raises(SpeechError) as e:
        parse_format("video/avi")
    assert e.value.reason == "unsupported_format"


def test_zero_bytes_is_an_empty_error():
    with pytest.raises(SpeechError) as e:
        decode_audio(b"")
    assert e.value.reason == "empty"
    assert "0 bytes" in e.value.message


@pytest.mark.parametrize("data", [b"hello, this is not audio at all" * 10,
                                  b"\x89PNG\r\n\x1a\n" + bytes(200)])
def test_wrong_format_is_refused(data):
    with pytest.raises(SpeechError) as e:
        decode_audio(data)
    assert e.value.reason == "unsupported_format"


def test_corrupt_container_is_undecodable(fixture_audio, encoder):
    webm = encoder(fixture_audio("zh_02.wav"), "webm", "libopus")
    broken = webm[:40] + bytes(range(256)) * 20
    with pytest.raises(SpeechError) as e:
        decode_audio(broken)
    assert e.value.reason in ("undecodable", "no_audio_stream")
    with pytest.raises(SpeechError) as e:
        decode_audio(b"RIFF\x24\x00\x00\x00WAVEjunk" + bytes(64))
    assert e.value.reason in ("undecodable", "no_audio_stream")


def test_ten_minute_file_is_refused_before_decoding_it_all():
    ten_min = _wav(np.zeros(16000 * 600, dtype=np.float32))  # 19 MB, under the byte cap
    tracemalloc.start()
    with pytest.raises(SpeechError) as e:
        decode_audio(ten_min)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert e.value.reason == "too_long"
    assert peak < 8 * 1024 * 1024  # refused on the header: nothing like 10 minutes of samples held


def test_long_stream_without_duration_stops_at_the_cap(fixture_audio, encoder):
    x = np.tile(fixture_audio("zh_00.wav"), 40)  # ~80 s
    webm = encoder(x, "webm", "libopus")
    with pytest.raises(SpeechError) as e:
        decode_audio(webm, max_seconds=30)
    assert e.value.reason == "too_long"
    with pytest.raises(SpeechError) as e:
        decode_audio(bytes(16000 * 2 * 200), "pcm_s16le")
    assert e.value.reason == "too_long"


def test_byte_cap_from_settings():
    s = SpeechSettings(max_bytes=1000)
    with pytest.raises(SpeechError) as e:
        decode_audio(_wav(np.zeros(16000, dtype=np.float32)), settings=s)
    assert e.value.reason == "too_large"


def test_clipped_audio_decodes_within_range(fixture_audio):
    x = np.clip(fixture_audio("zh_03.wav") * 20, -1, 1)
    y = decode_audio(encode_wav(x))
    assert np.abs(y).max() <= 1.0
    assert np.mean(np.abs(y) > 0.99) > 0.05


def test_error_json_carries_reason_and_message():
    try:
        decode_audio(b"")
    except SpeechError as exc:
        assert exc.to_json() == {"error": "empty", "message": "the audio is 0 bytes"}
