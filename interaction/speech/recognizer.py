"""Audio → Transcript: decode, find the speech, recognise, drop hallucinations, correct to the domain,
snap a transcript a homophone or two off the command language onto the sentence it sounds like,
and, when the free transcript is no usable command or names what nobody knows, ask the
grammar-constrained second pass."""
from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any, Optional, Union

import numpy as np

from .audio import decode_audio
from .correction import corrector, normalise
from .engines import Hypothesis, Recognition, get_recognizer
from .errors import SpeechError
from .settings import DATA_DIR, SAMPLE_RATE, SpeechSettings
from .vad import speech_spans

AudioInput = Union[bytes, bytearray, memoryview, np.ndarray]
WINDOW_SAMPLES = 30 * SAMPLE_RATE  # one Whisper window
CLIPPED_REFUSE = 0.1  # share of full-scale samples above which the transcript is withheld


@dataclass
class Transcript:
    """One utterance as text.

    text: the corrected transcript (simplified Chinese, domain homophones repaired), what
    language understanding reads; raw: what the engine wrote; t0/t1: start and end of the
    speech in seconds (the caller's clock, from ``t_start``), for the fusion window;
    language: the decoding language; confidence: the engine's, in [0, 1] (0 when nothing
    was heard); corrections: the replacements made; warnings: ``no_speech``, ``clipped``,
    ``hallucination``, ``truncated``, ``constrained`` (the text is the grammar-constrained
    second pass's choice, not the free transcript, which stays in ``raw``), ``unsupported``
    (the second pass found the free transcript unsupported by the audio and withheld it),
    ``snapped`` (the corrected transcript was no sentence of the command language and one that
    sounds nearly the same replaced it; corrections holds the change, category ``grammar``).
    """

    text: str
    raw: str
    t0: float
    t1: float
    language: str
    confidence: float
    corrections: list[dict] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)

    @property
    def empty(self) -> bool:
        return not self.text.strip()

    def to_json(self) -> dict[str, Any]:
        return {"text": self.text, "raw": self.raw, "t0": round(self.t0, 3), "t1": round(self.t1, 3),
                "language": self.language, "confidence": self.confidence,
                "corrections": list(self.corrections), "warnings": list(self.warnings)}

    @classmethod
    def from_json(cls, d: dict) -> "Transcript":
        return cls(text=d["text"], raw=d.get("raw", d["text"]), t0=float(d.get("t0", 0.0)),
                   t1=float(d.get("t1", 0.0)), language=d.get("language", "zh"),
                   confidence=float(d.get("confidence", 0.0)), corrections=list(d.get("corrections") or []),
                   warnings=list(d.get("warnings") or []))


@lru_cache(maxsize=1)
def _asr_data() -> dict:
    return json.loads((DATA_DIR / "asr.json").read_text(encoding="utf-8"))


_PUNCT = re.compile(r"[\s，。、！？,.!?;；:：]")
_LOOP = re.compile(r"(.{1,4}?)(?:[，,\s]*\1){3,}")
LOOP_SHARE = 0.5   # a transcript more than this much decoder loop is all invention
_CJK = re.compile(r"[\u3400-\u9fff]")


def strip_hallucinations(raw: str, prompt: str = "") -> tuple[str, bool]:
    """Remove the phrases Whisper invents on silence and noise, and an echo of the prompt.
    Returns the remaining text and whether anything was removed."""
    data = _asr_data()
    text = normalise(raw)
    bare = _PUNCT.sub("", text)
    prompt = normalise(prompt or data["prompt"])
    head = re.split(r"[：:]", prompt, maxsplit=1)
    header = _PUNCT.sub("", head[0]) if len(head) == 2 else ""
    prompt = _PUNCT.sub("", prompt)
    # An echo of the prompt: its header (机器人指令), or most of it word for word. A short
    # command that happens to occur in the prompt is not an echo.
    if (header and header in bare) or (len(bare) >= 0.6 * len(prompt) and bare in prompt):
        text = ""
    for phrase in sorted(data["hallucinations"], key=len, reverse=True):
        text = text.replace(normalise(phrase), "")
    # Decoder loops (铁铁铁铁, 夹钳夹钳夹钳) are what Whisper writes for sound it cannot read.
    # When the loop is most of the transcript, what is left beside it was read by a decoder
    # already lost (右转１右转１左转１右转１… leaves 右转，右转，左转): none of it is kept.
    looped = sum(len(_PUNCT.sub("", m.group(0))) for m in _LOOP.finditer(text))
    text = "" if looped > LOOP_SHARE * len(_PUNCT.sub("", text)) else _LOOP.sub("", text)
    text = re.sub(r"^[，。、！？:：\s]+|[，、:：\s]+$", "", text)
    if not _CJK.search(text):
        text = ""
    return text, _PUNCT.sub("", text) != bare


def choose_hypothesis(rec: Recognition, s: SpeechSettings):
    """Pick, from the engine's n-best list, the hypothesis that best reads as a command:
    its log-probability, plus a bonus for the share of it made of lexicon words after
    correction, minus the correction distance it needed (weights in data/asr.json).
    Returns (raw text, text after hallucination removal, whether anything was removed,
    CorrectionResult or None when correction is off)."""
    hyps = list(rec.hypotheses) or [Hypothesis(rec.text, 0.0)]
    if not s.correction:
        heard, removed = strip_hallucinations(hyps[0].text, s.prompt)
        return hyps[0].text, heard, removed, None
    weights = _asr_data()["rescoring"]
    fixer = corrector()
    best = None
    for h in hyps:
        heard, removed = strip_hallucinations(h.text, s.prompt)
        fixed = fixer.correct(heard)
        n = max(1, len(_CJK.findall(fixed.text)))
        score = (h.avg_logprob + weights["coverage"] * fixer.coverage(fixed.text)
                 - weights["correction"] * sum(c.distance for c in fixed.corrections) / n)
        if not heard:
            score = float("-inf")
        if best is None or score > best[0]:
            best = (score, h.text, heard, removed, fixed)
    _, raw, heard, removed, fixed = best
    return raw, heard, removed, fixed


def prompt_echo(text: str, prompt: str = "") -> bool:
    """Whether a transcript is made of pieces (two characters or more) of the decoding prompt:
    Whisper echoes and recombines it on sound it cannot read (检查前方，右转 / 检查右转右转)."""
    bare = _PUNCT.sub("", normalise(text))
    p = _PUNCT.sub("", normalise(prompt or _asr_data()["prompt"]))
    ok = [True] + [False] * len(bare)
    for i in range(2, len(bare) + 1):
        ok[i] = any(ok[j] and bare[j:i] in p for j in range(0, i - 1))
    return bool(bare) and ok[-1]


def usable_command(text: str, prompt: str = "") -> bool:
    """Whether a free transcript reads as an instruction: it parses into at least one action,
    and it is not a piece of the decoding prompt."""
    from interaction.language import parse

    if not _PUNCT.sub("", normalise(text)) or prompt_echo(text, prompt):
        return False
    command = parse(text)
    return bool(command.actions) and not command.error


@lru_cache(maxsize=1)
def _known_names() -> frozenset:
    """Every name a command may give a thing or a place: the grammar's objects and places, the
    language lexicon's objects, the world's places (names and aliases)."""
    from interaction.language.lexicon import default_lexicon
    from planning.world import load_places

    from .grammar import grammar

    g = grammar()
    names = set(g.slots.get("<OBJ>", ())) | set(g.slots.get("<PLACE>", ()))
    names |= {w for w in default_lexicon().raw.get("objects", []) if isinstance(w, str)}
    for p in load_places():
        names.update(p.names)
    return frozenset(n.lower() for n in names)


def unknown_names(text: str) -> list[str]:
    """The names of things and places in the parse of ``text`` that no lexicon, grammar or map
    knows (血混到二加四步态 -> 血): a free transcript that goes to 血 was misheard more likely than not."""
    from interaction.language import parse

    known = _known_names()
    out = []
    for action in parse(text).to_json()["actions"]:
        for slot in ("object", "target"):
            thing = action.get(slot) or {}
            names = [thing.get("name")] + list(thing.get("in") or [])
            at = thing.get("at") or {}
            names += [at.get("name")] + list(at.get("in") or [])
            out += [n for n in names if n and n.lower() not in known]
    return out


def constrained_config(adapted: bool) -> dict:
    """The second pass's settings (``data/asr.json`` → ``constrained``), with the adapted decoder's
    own calibration (``with_adapter``) over them when it runs."""
    cfg = dict(_asr_data()["constrained"])
    over = cfg.pop("with_adapter", {})
    return {**cfg, **over} if adapted else cfg


def constrained_pass(rec: Recognition, s: SpeechSettings, free_text: str = "", free_usable: bool = False):
    """Run the grammar-constrained search (``constrained.CommandSearch``) on the utterance, the
    free transcript scored alongside. Returns (the best text of the command language, or None
    when its calibrated score stays under the threshold in ``data/asr.json``, its mean log-probability
    given the audio under ``audio_floor`` (the adapted decoder's calibration, ``with_adapter``), or the free
    transcript, when it is a usable command (``free_usable``), does at least as well; the free
    transcript's calibrated score, or None). A free transcript that is no command does not
    compete: junk the audio seems to support (Whisper's best guess at robotic syllables) would
    otherwise hide the command the grammar found."""
    from .constrained import command_search

    if rec.encoded is None:
        return None, None
    search = command_search(get_recognizer(s), s)
    cfg = constrained_config(search.decoder.adapter is not None)
    cands = search.search(rec.encoded, beam=cfg["beam"], lam=cfg["lam"], lam_search=cfg["lam_search"],
                          max_tokens=cfg["max_tokens"], keep=cfg["keep"], extra=(free_text,))
    free = next((c for c in cands if c.text == free_text), None)
    free_score = free.score if free is not None else None
    best = next((c for c in cands if c.text != free_text), None)
    # A usable free transcript competes on the calibrated score, or (``compete: audio``, the adapted
    # decoder) on how well the audio alone supports each: both are sentences the decoder likes.
    key = (lambda c: c.audio) if cfg.get("compete") == "audio" else (lambda c: c.score)
    if (best is None or best.score < cfg["threshold"] or best.audio < cfg.get("audio_floor", -np.inf)
            or (free_usable and free is not None and key(free) >= key(best))):
        return None, free_score
    return best, free_score


def snap_to_grammar(text: str, heard: str, budget: float) -> Optional[tuple[float, str]]:
    """(cost, sentence): the sentence of the command language that sounds closest to the
    corrected transcript or to the one Whisper wrote (``heard``, normalised; ``Grammar.nearest``), when ``text`` is no
    sentence of it and one is within ``budget`` (summed syllable distances); else None.

    The lexicon pass repairs words one by one and can pick the wrong homophone where two terms
    sound alike (电路板 -> 电木板) or leave a word that is a term but not the one the sentence
    needs (取 for 去 before a place); the grammar knows which sentence both belong to."""
    from .grammar import grammar

    g = grammar()
    if g.accepts(text):
        return None
    distance = corrector().distance
    found = [c for c in (g.nearest(text, distance, budget), g.nearest(heard, distance, budget)) if c]
    return min(found) if found else None


def confirm_speech(x: np.ndarray) -> bool:
    """Second opinion from Silero VAD (bundled with faster-whisper, ONNX, a few ms per second of
    audio): rumble and brown noise pass the energy detector but are not voices, and Whisper
    spends seconds of fallback decoding on them before writing nothing."""
    from faster_whisper.vad import VadOptions, get_speech_timestamps

    opts = VadOptions(threshold=0.5, min_speech_duration_ms=150, min_silence_duration_ms=300, speech_pad_ms=100)
    return bool(get_speech_timestamps(x, opts))


def clipped_fraction(x: np.ndarray) -> float:
    """Share of samples at full scale (|x| ≥ 0.99)."""
    return float(np.mean(np.abs(x) >= 0.99)) if x.size else 0.0


def transcribe(audio: AudioInput, *, t_start: float = 0.0, fmt: Optional[str] = None,
               settings: Optional[SpeechSettings] = None) -> Transcript:
    """Turn one utterance (encoded bytes in any accepted format, or float32 16 kHz mono samples)
    into a Transcript. Silence and noise give an empty Transcript (``warnings`` says why)
    without running the model; undecodable or over-long input raises SpeechError. When the
    free transcript of a one-window utterance does not parse into an instruction, is an echo
    of the prompt, has a confidence under ``below_confidence`` (``data/asr.json``), or names a
    thing or place nobody knows (``unknown_names``), the constrained pass (``constrained.py``)
    may replace ``text`` with a sentence of the command language (warning ``constrained``;
    ``raw`` keeps the free transcript); a free transcript that parses competes with it."""
    s = settings or SpeechSettings.from_env()
    if isinstance(audio, np.ndarray):
        x = np.asarray(audio, dtype=np.float32).reshape(-1)
        if x.size > s.max_seconds * SAMPLE_RATE:
            raise SpeechError("too_long", f"the audio lasts {x.size / SAMPLE_RATE:.1f} s; "
                                          f"the limit is {s.max_seconds:g} s")
        x = np.nan_to_num(np.clip(x, -1.0, 1.0))
    else:
        x = decode_audio(bytes(audio), fmt, settings=s)
    duration = x.size / SAMPLE_RATE
    warnings: list[str] = []
    clipped = clipped_fraction(x)
    if clipped > 0.01:
        warnings.append("clipped")
    spans = speech_spans(x)
    if not spans:
        return Transcript(text="", raw="", t0=t_start, t1=t_start + duration, language=s.language,
                          confidence=0.0, warnings=warnings + ["no_speech"])
    t0, t1 = spans[0][1], spans[-1][2]
    a = max(0, int((t0 - 0.25) * SAMPLE_RATE))
    b = min(x.size, int((t1 + 0.35) * SAMPLE_RATE))
    if not confirm_speech(x[a:b]):
        return Transcript(text="", raw="", t0=t_start + t0, t1=t_start + t1, language=s.language,
                          confidence=0.0, warnings=warnings + ["no_speech"])
    engine = get_recognizer(s)
    n_best = s.n_best if s.correction else 1
    # One Whisper window holds the usual command; a longer upload is decoded utterance by
    # utterance (the VAD's cuts), so each gets its own n-best rescoring.
    pieces = [x[a:b]] if b - a <= WINDOW_SAMPLES else [u for u, _, _ in spans]
    raws, heards, texts, corrections, confidences = [], [], [], [], []
    for piece in pieces:
        rec = engine.recognize(piece, n_best=n_best, settings=s)
        raw, heard, removed, fixed = choose_hypothesis(rec, s)
        if removed:
            warnings.append("hallucination")
        offset = sum(len(t) + 1 for t in texts)
        if fixed is not None:
            piece_text = fixed.text
            corrections += [{**c.to_json(), "start": c.start + offset} for c in fixed.corrections]
        else:
            piece_text = heard
        raws.append(raw)
        heards.append(heard)
        if piece_text:
            texts.append(piece_text)
            confidences.append(rec.confidence)
    raw = "，".join(r for r in raws if r)
    text = "，".join(t.rstrip("。，") for t in texts)
    confidence = round(float(np.mean(confidences)), 4) if confidences else 0.0
    cfg = constrained_config(s.constrained and s.adapter_file() is not None)
    if s.constrained and len(pieces) == 1 and text and not prompt_echo(text, s.prompt):
        snapped = snap_to_grammar(text, heards[0], cfg["snap_budget"])
        if snapped is not None:
            cost, sentence = snapped
            corrections = [{"start": 0, "heard": text, "written": sentence, "category": "grammar",
                            "distance": cost}]
            text = sentence
            warnings.append("snapped")
    usable = s.constrained and len(pieces) == 1 and usable_command(text, s.prompt)
    # A command that names a thing or place nobody knows gets the grammar's second opinion too;
    # being usable, the free transcript competes with it and stays unless the grammar's does better.
    doubtful = usable and bool(unknown_names(text))
    if s.constrained and len(pieces) == 1 and (confidence < cfg["below_confidence"] or not usable or doubtful):
        # Robotic or unclear speech: free decoding wandered off, but Whisper can still tell
        # which instruction of the command language it heard (see constrained.py).
        cand, free_score = constrained_pass(rec, s, text, usable)
        if cand is not None:
            text, corrections = cand.text, []
            confidence = round(float(np.exp(cand.audio)), 4)
            warnings = [w for w in warnings if w != "hallucination"] + ["constrained"]
        elif text and (free_score is None
                       or free_score < cfg["threshold" if prompt_echo(text, s.prompt) else "free_floor"]):
            # A transcript the audio does not support (scored the same way, it does worse than
            # null audio would) is Whisper's invention, an echo of its prompt most often; no
            # command is better than a wrong one.
            text, corrections = "", []
            warnings.append("unsupported")
    warnings = list(dict.fromkeys(warnings))
    if clipped > CLIPPED_REFUSE and text:
        # Speech this saturated comes out as confident nonsense; a wrong command is worse
        # than none, so the operator is told (warning ``clipped``) and nothing is executed.
        text, corrections = "", []
    if len(text) > s.max_text_chars:
        text = text[: s.max_text_chars]
        warnings.append("truncated")
    if not text:
        warnings.append("no_speech")
    return Transcript(text=text, raw=raw, t0=t_start + t0, t1=t_start + t1, language=rec.language,
                      confidence=confidence if text else 0.0, corrections=corrections, warnings=warnings)


def warm_up(settings: Optional[SpeechSettings] = None) -> None:
    """Load everything the first utterance would otherwise wait for: the model (joined if
    needed), the Silero VAD, the lexicon index and jieba's dictionary, and with the second pass
    on, its grammar, torch decoder and null-audio memory (a few seconds). Call at service start."""
    from .correction import _jieba

    s = settings or SpeechSettings.from_env()
    engine = get_recognizer(s)
    if s.constrained and hasattr(engine, "model_path"):
        from .constrained import command_search

        command_search(engine, s).null_memory()
    confirm_speech(np.zeros(SAMPLE_RATE, dtype=np.float32))
    corrector()
    _jieba()


def understand(audio: AudioInput, *, t_start: float = 0.0, fmt: Optional[str] = None,
               settings: Optional[SpeechSettings] = None):
    """Audio → (Transcript, Command): the corrected transcript parsed by ``interaction.language``;
    the Command's ``text`` is the corrected transcript."""
    from interaction.language import parse

    tr = transcribe(audio, t_start=t_start, fmt=fmt, settings=settings)
    return tr, parse(tr.text)
