"""CornerNet-Squeeze (Law et al., 2019) in plain PyTorch.

A stem that downsamples three times (output stride 8), hourglass stacks of fire modules
(stride-2 fire modules to go down, transposed convolutions to go up), top-left and
bottom-right corner pooling (cummax, so it runs anywhere), and per corner a class heatmap, an
embedding and an offset head. A hand head (one logit per corner: right hand vs left) is added
so detections can say which hand makes the posture.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, field

import torch
from torch import nn

STRIDE = 8


@dataclass
class CornerNetConfig:
    """Network and input size. ``input_size`` is (width, height); both must be multiples of
    STRIDE * 2**len(hg_dims - 1) so every hourglass level halves exactly."""
    name: str
    input_size: tuple[int, int]
    stem_dims: tuple[int, int, int]
    hg_dims: tuple[int, ...]
    hg_mods: tuple[int, ...]
    stacks: int
    cnv_dim: int
    pool_dim: int
    num_classes: int = 25
    score_threshold: float = 0.3
    top_k: int = 20
    extra: dict = field(default_factory=dict)

    def to_json(self) -> dict:
        return asdict(self)

    @classmethod
    def from_json(cls, d: dict) -> "CornerNetConfig":
        d = dict(d)
        for k in ("input_size", "stem_dims", "hg_dims", "hg_mods"):
            d[k] = tuple(d[k])
        return cls(**d)


CONFIGS = {
    # The paper's network: 511 input (padded to 512), two hourglass stacks, CornerNet-Squeeze widths.
    "paper": CornerNetConfig("paper", (512, 512), (128, 256, 256), (256, 256, 384, 384, 512),
                             (2, 2, 2, 2, 2, 4), stacks=2, cnv_dim=256, pool_dim=128),
    # Trains on two shared CPU cores: one slim stack, 192 x 160 input (a 4:3 frame letterboxed).
    "cpu": CornerNetConfig("cpu", (192, 160), (16, 32, 48), (48, 64, 96), (1, 1, 2), stacks=1,
                           cnv_dim=48, pool_dim=24),
}


def conv_bn(cin: int, cout: int, k: int = 3, stride: int = 1, relu: bool = True) -> nn.Sequential:
    layers = [nn.Conv2d(cin, cout, k, stride=stride, padding=k // 2, bias=False), nn.BatchNorm2d(cout)]
    if relu:
        layers.append(nn.ReLU(inplace=True))
    return nn.Sequential(*layers)


class Residual(nn.Module):
    def __init__(self, cin: int, cout: int, stride: int = 1):
        super().__init__()
        self.a = conv_bn(cin, cout, 3, stride)
        self.b = conv_bn(cout, cout, 3, 1, relu=False)
        self.skip = (nn.Identity() if stride == 1 and cin == cout else conv_bn(cin, cout, 1, stride, relu=False))
        self.relu = nn.ReLU(inplace=True)

    def forward(self, x):
        return self.relu(self.b(self.a(x)) + self.skip(x))


class Fire(nn.Module):
    """Fire module of CornerNet-Squeeze: 1x1 squeeze, then 1x1 and 3x3 depthwise expands."""

    def __init__(self, cin: int, cout: int, stride: int = 1, squeeze_ratio: int = 2):
        super().__init__()
        sq = max(8, cout // squeeze_ratio)
        self.squeeze = conv_bn(cin, sq, 1)
        half = cout // 2
        self.e1 = nn.Conv2d(sq, half, 1, stride=stride, bias=False)
        self.e3 = nn.Conv2d(sq, cout - half, 3, stride=stride, padding=1, bias=False,
                            groups=sq if (cout - half) % sq == 0 else 1)
        self.bn = nn.BatchNorm2d(cout)
        self.skip = stride == 1 and cin == cout
        self.relu = nn.ReLU(inplace=True)

    def forward(self, x):
        s = self.squeeze(x)
        y = self.bn(torch.cat([self.e1(s), self.e3(s)], 1))
        return self.relu(y + x if self.skip else y)


def _fires(cin: int, cout: int, n: int, stride: int = 1) -> nn.Sequential:
    mods = [Fire(cin, cout, stride)] + [Fire(cout, cout) for _ in range(max(0, n - 1))]
    return nn.Sequential(*mods)


class Hourglass(nn.Module):
    def __init__(self, dims, mods):
        super().__init__()
        cur, nxt = dims[0], dims[1]
        self.up1 = _fires(cur, cur, mods[0])
        self.low1 = _fires(cur, nxt, mods[0], stride=2)
        self.low2 = Hourglass(dims[1:], mods[1:]) if len(dims) > 2 else _fires(nxt, nxt, mods[1])
        self.low3 = nn.Sequential(*([Fire(nxt, nxt) for _ in range(max(0, mods[0] - 1))] + [Fire(nxt, cur)]))
        self.up2 = nn.ConvTranspose2d(cur, cur, 4, stride=2, padding=1)

    def forward(self, x):
        return self.up1(x) + self.up2(self.low3(self.low2(self.low1(x))))


def top_pool(x):
    """Each location takes the max over itself and everything below it."""
    return x.flip(2).cummax(2).values.flip(2)


def left_pool(x):
    """Each location takes the max over itself and everything to its right."""
    return x.flip(3).cummax(3).values.flip(3)


def bottom_pool(x):
    return x.cummax(2).values


def right_pool(x):
    return x.cummax(3).values


class CornerPool(nn.Module):
    """Corner pooling module: two pooled branches summed, plus a skip (CornerNet fig. 7)."""

    def __init__(self, dim: int, pool_dim: int, corner: str):
        super().__init__()
        self.pools = (top_pool, left_pool) if corner == "tl" else (bottom_pool, right_pool)
        self.p1 = conv_bn(dim, pool_dim)
        self.p2 = conv_bn(dim, pool_dim)
        self.p = conv_bn(pool_dim, dim, relu=False)
        self.skip = conv_bn(dim, dim, 1, relu=False)
        self.relu = nn.ReLU(inplace=True)
        self.out = conv_bn(dim, dim)

    def forward(self, x):
        a = self.pools[0](self.p1(x))
        b = self.pools[1](self.p2(x))
        return self.out(self.relu(self.p(a + b) + self.skip(x)))


def _head(dim: int, cout: int, bias: float = 0.0) -> nn.Sequential:
    h = nn.Sequential(nn.Conv2d(dim, dim, 1), nn.ReLU(inplace=True), nn.Conv2d(dim, cout, 1))
    nn.init.constant_(h[-1].bias, bias)
    return h


class CornerHeads(nn.Module):
    """For one corner type: heatmap (classes), embedding (1), offset (2), hand (1)."""

    def __init__(self, dim: int, pool_dim: int, classes: int, corner: str):
        super().__init__()
        self.pool = CornerPool(dim, pool_dim, corner)
        self.heat = _head(dim, classes, bias=-2.19)
        self.emb = _head(dim, 1)
        self.off = _head(dim, 2)
        self.hand = _head(dim, 1)

    def forward(self, x):
        y = self.pool(x)
        return {"heat": self.heat(y), "emb": self.emb(y), "off": self.off(y), "hand": self.hand(y)}


class CornerNetSqueeze(nn.Module):
    def __init__(self, cfg: CornerNetConfig):
        super().__init__()
        self.cfg = cfg
        s0, s1, s2 = cfg.stem_dims
        d = cfg.hg_dims[0]
        self.stem = nn.Sequential(conv_bn(3, s0, 7, 2), Residual(s0, s1, 2), Residual(s1, s2, 2),
                                  *( [conv_bn(s2, d, 1)] if s2 != d else []))
        self.hgs = nn.ModuleList([Hourglass(cfg.hg_dims, cfg.hg_mods) for _ in range(cfg.stacks)])
        self.cnvs = nn.ModuleList([conv_bn(d, cfg.cnv_dim) for _ in range(cfg.stacks)])
        self.tl = nn.ModuleList([CornerHeads(cfg.cnv_dim, cfg.pool_dim, cfg.num_classes, "tl") for _ in range(cfg.stacks)])
        self.br = nn.ModuleList([CornerHeads(cfg.cnv_dim, cfg.pool_dim, cfg.num_classes, "br") for _ in range(cfg.stacks)])
        self.inter = nn.ModuleList([conv_bn(d, d, 1, relu=False) for _ in range(cfg.stacks - 1)])
        self.cnv_inter = nn.ModuleList([conv_bn(cfg.cnv_dim, d, 1, relu=False) for _ in range(cfg.stacks - 1)])
        self.inter_res = nn.ModuleList([Residual(d, d) for _ in range(cfg.stacks - 1)])
        self.register_buffer("mean", torch.tensor([0.485, 0.456, 0.406]).view(1, 3, 1, 1) * 255)
        self.register_buffer("std", torch.tensor([0.229, 0.224, 0.225]).view(1, 3, 1, 1) * 255)

    def forward(self, x, all_stacks: bool = False):
        """``x``: (N, 3, H, W) float RGB 0..255. Returns a list (one per stack when
        ``all_stacks``, else the last) of (tl, br) head dicts at stride 8."""
        x = self.stem((x - self.mean) / self.std)
        outs = []
        for i in range(self.cfg.stacks):
            cnv = self.cnvs[i](self.hgs[i](x))
            if all_stacks or i == self.cfg.stacks - 1:
                outs.append((self.tl[i](cnv), self.br[i](cnv)))
            if i < self.cfg.stacks - 1:
                x = self.inter_res[i](torch.relu(self.inter[i](x) + self.cnv_inter[i](cnv)))
        return outs


def param_count(model: nn.Module) -> int:
    return sum(p.numel() for p in model.parameters())
