"""Second recognition pass: Whisper steered through the command grammar, scored against null audio.

Whisper base cannot read robotic speech (espeak-ng's pinyin voice) in free decoding: it
writes junk or echoes its prompt. Yet when it only has to *choose* between texts of the
command language, the acoustic evidence is there. This pass runs a token-synchronous
beam search whose every hypothesis stays inside ``grammar.Grammar``; a token's score is
its log-probability given the utterance minus ``lam`` times its log-probability given
null audio (faint noise, encoded the same way), which cancels the decoder's prior for
texts it likes regardless of the sound (short or frequent sentences). The finished
candidates are re-scored with the tokenisation Whisper itself would use for the whole
text and the mean per token is the final score; the caller accepts the best one only
above a threshold (``data/asr.json`` → ``constrained``), so that off-domain speech and
noise are not forced into a command. With the decoder adapter (adapt.py, on by default with the
bundled model) the decoder has learnt the voices and the register, and the pass takes its own
calibration (``constrained.with_adapter``: runs on every utterance, an audio floor, numbers as
spoken).
"""
from __future__ import annotations

import threading
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import torch

from .decoder import Memory, WhisperDecoder, get_decoder
from .grammar import ENDINGS, JOINERS, MAX_CLAUSES, POLITE, Grammar, Node, grammar
from .settings import SAMPLE_RATE

# Phases of a sentence: 0 before the opener, 2k - 1 in clause k, 2k after it, _END after
# the final particle.
_POLITE, _C1 = 0, 1
_END = 2 * MAX_CLAUSES + 1


def encode(model, audio: np.ndarray) -> np.ndarray:
    """Whisper's encoder output (faster-whisper ``model``) for one utterance (≤ 30 s), as float32
    (1, 1500, dim)."""
    from faster_whisper.audio import pad_or_trim

    feats = pad_or_trim(model.feature_extractor(audio)[..., : model.feature_extractor.nb_max_frames])
    return np.asarray(model.encode(feats), dtype=np.float32)


@dataclass(frozen=True)
class Candidate:
    """A text of the command language and its calibrated score (mean per token of
    log P(token | audio) − lam · log P(token | null audio)); ``audio``/``null`` are the two means."""

    text: str
    score: float
    audio: float
    null: float


class CommandSearch:
    """Beam search over the command grammar for one Whisper model; thread-safe."""

    def __init__(self, model, model_path, g: Grammar | None = None, adapter=None):
        from faster_whisper.tokenizer import Tokenizer

        self.model = model
        self.model_path = model_path
        self.decoder: WhisperDecoder = get_decoder(model_path, adapter)
        self.grammar = g or grammar()
        self.tok = Tokenizer(model.hf_tokenizer, True, task="transcribe", language="zh")
        self.eot = self.tok.eot
        self.start = list(self.tok.sot_sequence) + [self.tok.no_timestamps]
        self._moves: dict[tuple, dict[int, list[tuple]]] = {}
        self._lock = threading.Lock()
        self._null: Memory | None = None
        # The closed vocabulary of the search: every token of every word of the grammar.
        words = set(POLITE) | set(JOINERS) | set(ENDINGS)
        for values in self.grammar.slots.values():
            words.update(values)
        stack = [self.grammar.clauses]
        while stack:
            node = stack.pop()
            words.update(k for k in node.children if k not in self.grammar.slots)
            stack.extend(node.children.values())
        vocab = sorted({t for w in words if w for t in self._tokens(w)} | {self.eot})
        self.column = {t: i for i, t in enumerate(vocab)}
        self.out = self.decoder.embed[torch.tensor(vocab)]

    @property
    def base_decoder(self) -> WhisperDecoder:
        """The decoder without the adapter (what the adapter trains against)."""
        return get_decoder(self.model_path)

    # ---- the grammar as a token automaton ------------------------------------------
    @lru_cache(maxsize=None)
    def _tokens(self, word: str) -> tuple[int, ...]:
        return tuple(self.tok.encode(word))

    def _words(self, phase: int, node: Node | None) -> tuple[list[tuple[str, int, Node | None]], bool]:
        """Words that may come next at a word boundary (word, phase after, node after), with
        epsilon moves followed; and whether the sentence may end here."""
        out: list[tuple[str, int, Node | None]] = []
        can_end = False
        stack = [(phase, node)]
        seen = set()
        while stack:
            ph, nd = stack.pop()
            key = (ph, id(nd))
            if key in seen:
                continue
            seen.add(key)
            if ph == _POLITE:
                out += [(w, _C1, self.grammar.clauses) for w in POLITE]
                stack.append((_C1, self.grammar.clauses))
            elif ph < _END and ph % 2 == 1:
                for item, child in nd.children.items():
                    out += [(w, ph, child) for w in self.grammar.words(item)]
                if nd.end:
                    stack.append((ph + 1, None))
            elif ph < _END:
                if ph < 2 * MAX_CLAUSES:
                    out += [(w, ph + 1, self.grammar.clauses) for w in JOINERS if w]
                    stack.append((ph + 1, self.grammar.clauses))
                out += [(w, _END, None) for w in ENDINGS]
                can_end = True
            else:
                can_end = True
        return out, can_end

    def _boundary(self, phase: int, node: Node | None) -> dict[int, list[tuple]]:
        """First token → states after it, from a word boundary (cached per grammar position)."""
        key = (phase, id(node))
        moves = self._moves.get(key)
        if moves is None:
            words, can_end = self._words(phase, node)
            moves = {}
            for w, ph, nd in words:
                toks = self._tokens(w)
                if toks:
                    moves.setdefault(toks[0], []).append((ph, nd, toks[1:]))
            if can_end:
                moves[self.eot] = []
            with self._lock:
                self._moves[key] = moves
        return moves

    def _next(self, states: frozenset) -> dict[int, frozenset]:
        out: dict[int, set] = {}
        for ph, nd, rest in states:
            if rest:
                out.setdefault(rest[0], set()).add((ph, nd, rest[1:]))
            else:
                for t, nxt in self._boundary(ph, nd).items():
                    out.setdefault(t, set()).update(nxt)
        return {t: frozenset(s) for t, s in out.items()}

    # ---- scoring ---------------------------------------------------------------------
    def null_memory(self) -> Memory:
        """Cross-attention memory of null audio (2 s of faint noise), computed once."""
        if self._null is None:
            rng = np.random.default_rng(0)
            x = (rng.standard_normal(2 * SAMPLE_RATE) * 0.003).astype(np.float32)
            self._null = self.decoder.memory(self.encode(x))
        return self._null

    def encode(self, audio: np.ndarray) -> np.ndarray:
        return encode(self.model, audio)

    def _text(self, ids: list[int]) -> str:
        return self.tok.decode(ids).strip()

    @torch.inference_mode()
    def search(self, encoded: np.ndarray, beam: int = 8, lam: float = 1.0, max_tokens: int = 48,
               keep: int = 6, lam_search: float | None = None, extra: tuple[str, ...] = ()) -> list[Candidate]:
        """The best texts of the command language for an encoder output, best first. ``lam``
        weighs the null audio in the final score, ``lam_search`` (default ``lam``) in the beam;
        ``extra`` texts (the free transcript) are scored alongside the finished candidates."""
        ls = lam if lam_search is None else lam_search
        dec = self.decoder
        mems = (dec.memory(encoded), self.null_memory())
        # Rows [0, k) of every batch are the hypotheses against the utterance, rows [k, 2k)
        # the same hypotheses against null audio.
        lp, state = dec.step(torch.tensor([self.start] * 2), dec.empty_state(2), list(mems), self.out)
        la, ln = lp[:1, -1].numpy(), lp[1:, -1].numpy()
        hyps = [((), frozenset({(_POLITE, None, ())}), 0.0, 0.0)]   # tokens, grammar states, audio, null
        finished: list[tuple[float, tuple[int, ...]]] = []
        for _ in range(max_tokens):
            cands = []
            for i, (toks, gst, sa, sn) in enumerate(hyps):
                for t, nxt in self._next(gst).items():
                    col = self.column[t]
                    a, n = sa + float(la[i, col]), sn + float(ln[i, col])
                    if t == self.eot:
                        finished.append(((a - ls * n) / (len(toks) + 1), toks))
                    else:
                        cands.append((a - ls * n, i, t, nxt, a, n))
            if not cands:
                break
            cands.sort(key=lambda c: -c[0])
            cands = cands[:beam]
            # A live hypothesis that cannot catch up with the best finished one is dropped:
            # its mean so far is an optimistic bound only loosely, so allow a margin.
            if finished:
                best = max(f[0] for f in finished)
                cands = [c for c in cands if c[0] / (len(hyps[c[1]][0]) + 1) > best - 1.5] or []
                if not cands:
                    break
            parents = [c[1] for c in cands]
            k = len(hyps)
            hyps = [(hyps[c[1]][0] + (c[2],), c[3], c[4], c[5]) for c in cands]
            tokens = torch.tensor([[c[2]] for c in cands] * 2)
            state = state.select(parents + [k + p for p in parents])
            lp, state = dec.step(tokens, state, list(mems), self.out)
            k = len(cands)
            la, ln = lp[:k, -1].numpy(), lp[k:, -1].numpy()
        finished.sort(key=lambda f: -f[0])
        texts = list(dict.fromkeys(self._text(list(t)) for _, t in finished))[:keep]
        return self.rescore(mems, list(dict.fromkeys(texts + [t for t in extra if t])), lam)

    @torch.inference_mode()
    def rescore(self, mems: tuple[Memory, Memory], texts: list[str], lam: float) -> list[Candidate]:
        """Score whole texts in Whisper's own tokenisation; best first."""
        if not texts:
            return []
        seqs = [list(self.tok.encode(t)) + [self.eot] for t in texts]
        width = max(len(s) for s in seqs)
        ids = torch.tensor([self.start + s + [self.eot] * (width - len(s)) for s in seqs])
        k = len(seqs)
        lp, _ = self.decoder.step(torch.cat([ids[:, :-1]] * 2), self.decoder.empty_state(2 * k), list(mems))
        n0 = len(self.start) - 1
        means = [[float(np.mean([lp[g * k + i, n0 + j, s[j]].item() for j in range(len(s))]))
                  for i, s in enumerate(seqs)] for g in range(2)]
        out = [Candidate(t, a - lam * n, a, n) for t, a, n in zip(texts, *means)]
        return sorted(out, key=lambda c: -c.score)


_searches: dict[str, CommandSearch] = {}
_searches_lock = threading.Lock()


def command_search(engine, settings=None) -> CommandSearch:
    """The shared search of a FasterWhisperRecognizer (grammar and decoder built on first use), its
    decoder adapted as ``settings`` (default: the engine's) say (``SpeechSettings.adapter_file``)."""
    from dataclasses import replace

    from .recognizer import constrained_config

    adapter = (settings or engine.settings).adapter_file()
    written = constrained_config(adapter is not None).get("numbers", "both")
    key = f"{engine.model_path}|{adapter}|{written}"
    with _searches_lock:
        if key not in _searches:
            g = grammar()
            if written != "both":
                # Numbers the search may write in one form only (the grammar still reads both).
                from .grammar import numbers

                g = replace(g, slots={**g.slots, "<NUM>": numbers(written)})
            _searches[key] = CommandSearch(engine.model, engine.model_path, g, adapter=adapter)
        return _searches[key]
