"""Whisper's text decoder in plain torch, read from the CTranslate2 model file, with a key/value cache.

CTranslate2 decodes fast but has no step-by-step interface: every ``generate`` call
re-runs the prompt and re-projects the 1500 encoder frames for each batch row, so a
beam search steered from Python would cost a full decode per step. This module loads
the same weights (``model.bin``, float16) into torch once and keeps, per utterance,
the cross-attention keys/values of the encoder output and, per hypothesis, the
self-attention cache: one step of a beam is then a few small matrix products. The
encoder stays in CTranslate2 (``WhisperModel.encode``). A decoder adapter (adapt.py) is merged
into the weights at load; ``forward``/``project`` also take the adapter's training layers.
"""
from __future__ import annotations

import struct
import threading
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from .errors import SpeechError

_TYPES = {0: np.float32, 1: np.int8, 2: np.int16, 3: np.int32, 4: np.float16}


def read_ct2(path: Path, prefix: str = "decoder/") -> dict[str, np.ndarray]:
    """The variables of a CTranslate2 model file whose names start with ``prefix`` (format of
    ``ctranslate2.specs.model_spec.ModelSpec._serialize``, binary version 6)."""
    data = memoryview(Path(path).read_bytes())
    off = 0

    def take(fmt: str):
        nonlocal off
        v = struct.unpack_from(fmt, data, off)[0]
        off += struct.calcsize(fmt)
        return v

    def string() -> str:
        nonlocal off
        n = take("H")
        s = bytes(data[off:off + n - 1]).decode("utf-8")
        off += n
        return s

    version = take("I")
    if version < 5:
        raise SpeechError("model_corrupt", f"{path}: CTranslate2 binary version {version} is not supported")
    string()
    take("I")
    out: dict[str, np.ndarray] = {}
    for _ in range(take("I")):
        name = string()
        dims = [take("I") for _ in range(take("B"))]
        dtype = _TYPES[take("B")]
        nbytes = take("I")
        if name.startswith(prefix):
            out[name[len(prefix):]] = np.frombuffer(data[off:off + nbytes], dtype=dtype).reshape(dims).copy()
        off += nbytes
    for _ in range(take("I")):
        alias, target = string(), string()
        if alias.startswith(prefix) and target.startswith(prefix):
            out[alias[len(prefix):]] = out[target[len(prefix):]]
    return out


@dataclass
class Memory:
    """Cross-attention keys and values of one encoder output, per layer: (1, heads, frames, 64)."""

    keys: list[torch.Tensor]
    values: list[torch.Tensor]


@dataclass
class State:
    """Self-attention cache of a batch of hypotheses, per layer: (batch, heads, steps, 64)."""

    keys: list[torch.Tensor]
    values: list[torch.Tensor]

    @property
    def length(self) -> int:
        return self.keys[0].shape[2]

    def select(self, rows: torch.Tensor | list[int]) -> "State":
        idx = torch.as_tensor(rows, dtype=torch.long)
        return State([k.index_select(0, idx) for k in self.keys], [v.index_select(0, idx) for v in self.values])


class WhisperDecoder:
    """The decoder of a CTranslate2 Whisper model (pre-norm transformer, GELU, tied output)."""

    def __init__(self, model_path: Path, adapter: Path | None = None):
        w = read_ct2(Path(model_path) / "model.bin")
        t = lambda a: torch.from_numpy(np.asarray(a, dtype=np.float32))  # noqa: E731
        self.heads = int(w["num_heads"]) if "num_heads" in w else 8
        self.embed = t(w["embeddings/weight"])
        self.pos = t(w["position_encodings/encodings"])
        self.dim = self.embed.shape[1]
        self.layers = []
        i = 0
        while f"layer_{i}/ffn/linear_0/weight" in w:
            p = f"layer_{i}/"
            self.layers.append({k: t(w[p + k]) for k in (
                "self_attention/layer_norm/gamma", "self_attention/layer_norm/beta",
                "self_attention/linear_0/weight", "self_attention/linear_0/bias",
                "self_attention/linear_1/weight", "self_attention/linear_1/bias",
                "attention/layer_norm/gamma", "attention/layer_norm/beta",
                "attention/linear_0/weight", "attention/linear_0/bias",
                "attention/linear_1/weight", "attention/linear_1/bias",
                "attention/linear_2/weight", "attention/linear_2/bias",
                "ffn/layer_norm/gamma", "ffn/layer_norm/beta",
                "ffn/linear_0/weight", "ffn/linear_0/bias", "ffn/linear_1/weight", "ffn/linear_1/bias")})
            i += 1
        self.norm = (t(w["layer_norm/gamma"]), t(w["layer_norm/beta"]))
        self.head_dim = self.dim // self.heads
        self.adapter = adapter
        if adapter is not None:
            # The adapter's low-rank updates, merged into the weights once: no cost per step.
            from .adapt import load_adapter

            for (li, name), delta in load_adapter(Path(adapter), self).items():
                self.layers[li][name + "/weight"] = self.layers[li][name + "/weight"] + delta

    @staticmethod
    def _lin(x: torch.Tensor, layer: dict, name: str) -> torch.Tensor:
        """The projection ``name`` of a layer; a ``name/lora`` entry (A, B, scale), as the adapter's
        training passes it, adds its low-rank term beside the frozen weight."""
        y = torch.nn.functional.linear(x, layer[name + "/weight"], layer[name + "/bias"])
        lora = layer.get(name + "/lora")
        if lora is not None:
            a, b, scale = lora
            y = y + scale * torch.nn.functional.linear(torch.nn.functional.linear(x, a), b)
        return y

    def _split(self, x: torch.Tensor) -> torch.Tensor:
        b, n, _ = x.shape
        return x.view(b, n, self.heads, self.head_dim).transpose(1, 2)

    @torch.inference_mode()
    def memory(self, encoded: np.ndarray) -> Memory:
        """Project an encoder output (1, frames, dim) into every layer's cross-attention keys/values."""
        return self.project(torch.from_numpy(np.asarray(encoded, dtype=np.float32)))

    def project(self, x: torch.Tensor, layers: list[dict] | None = None) -> Memory:
        """``memory`` for a tensor of encoder outputs (batch, frames, dim), differentiable; ``layers``:
        weights to use instead of the model's (the adapter's training passes its own)."""
        keys, values = [], []
        for layer in layers or self.layers:
            kv = self._lin(x, layer, "attention/linear_1")
            k, v = kv.split(self.dim, dim=-1)
            keys.append(self._split(k))
            values.append(self._split(v))
        return Memory(keys, values)

    def empty_state(self, batch: int = 1) -> State:
        z = torch.zeros(batch, self.heads, 0, self.head_dim)
        return State([z] * len(self.layers), [z] * len(self.layers))

    @torch.inference_mode()
    def step(self, tokens: torch.Tensor, state: State, memory: Memory | list[Memory],
             out: torch.Tensor | None = None) -> tuple[torch.Tensor, State]:
        """``forward`` without gradients."""
        return self.forward(tokens, state, memory, out)

    def forward(self, tokens: torch.Tensor, state: State, memory: Memory | list[Memory],
                out: torch.Tensor | None = None, layers: list[dict] | None = None) -> tuple[torch.Tensor, State]:
        """Feed ``tokens`` (batch, n) after the cached ``state``; returns log-probabilities of the
        next token after each position (batch, n, vocab) and the extended state. A list of
        memories splits the batch into that many equal blocks of rows, block i attending to
        memory i (one pass scores hypotheses against the utterance and null audio). ``out``:
        rows of the output embedding to normalise over instead of the whole vocabulary (a
        closed vocabulary is 50 times cheaper to project onto). ``layers``: as in ``project``."""
        ln = torch.nn.functional.layer_norm
        lin = torch.nn.functional.linear
        sdpa = torch.nn.functional.scaled_dot_product_attention
        b, n = tokens.shape
        mems = memory if isinstance(memory, list) else [memory]
        rows = b // len(mems)
        start = state.length
        x = self.embed[tokens] + self.pos[start:start + n]
        causal = n > 1
        keys, values = [], []
        for li, layer in enumerate(layers or self.layers):
            h = ln(x, (self.dim,), layer["self_attention/layer_norm/gamma"], layer["self_attention/layer_norm/beta"])
            q, k, v = self._lin(h, layer, "self_attention/linear_0").split(self.dim, -1)
            k = torch.cat([state.keys[li], self._split(k)], dim=2)
            v = torch.cat([state.values[li], self._split(v)], dim=2)
            keys.append(k)
            values.append(v)
            if causal:
                mask = torch.ones(n, start + n, dtype=torch.bool).tril(diagonal=start)
                a = sdpa(self._split(q), k, v, attn_mask=mask)
            else:
                a = sdpa(self._split(q), k, v)
            x = x + self._lin(a.transpose(1, 2).reshape(b, n, self.dim), layer, "self_attention/linear_1")
            h = ln(x, (self.dim,), layer["attention/layer_norm/gamma"], layer["attention/layer_norm/beta"])
            q = self._split(self._lin(h, layer, "attention/linear_0"))
            # Cross-attention has no mask, so every query of a block of hypotheses can go in
            # one row block against their shared memory (no copy of it per hypothesis).
            parts = []
            for gi, mem in enumerate(mems):
                qg = q[gi * rows:(gi + 1) * rows].transpose(0, 1).reshape(1, self.heads, rows * n, self.head_dim)
                parts.append(sdpa(qg, mem.keys[li], mem.values[li])
                             .reshape(self.heads, rows, n, self.head_dim).transpose(0, 1))
            a = torch.cat(parts) if len(parts) > 1 else parts[0]
            x = x + self._lin(a.transpose(1, 2).reshape(b, n, self.dim), layer, "attention/linear_2")
            h = ln(x, (self.dim,), layer["ffn/layer_norm/gamma"], layer["ffn/layer_norm/beta"])
            h = lin(torch.nn.functional.gelu(lin(h, layer["ffn/linear_0/weight"], layer["ffn/linear_0/bias"])),
                    layer["ffn/linear_1/weight"], layer["ffn/linear_1/bias"])
            x = x + h
        x = ln(x, (self.dim,), *self.norm)
        return torch.log_softmax(x @ (self.embed if out is None else out).T, dim=-1), State(keys, values)


_decoders: dict[str, WhisperDecoder] = {}
_lock = threading.Lock()


def get_decoder(model_path: Path, adapter: Path | None = None) -> WhisperDecoder:
    """The shared decoder of the model folder ``model_path`` (with ``adapter`` merged in), loaded on
    first use."""
    key = f"{Path(model_path).resolve()}|{adapter and Path(adapter).resolve()}"
    with _lock:
        if key not in _decoders:
            _decoders[key] = WhisperDecoder(Path(model_path), adapter)
        return _decoders[key]
