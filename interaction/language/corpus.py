"""The annotated instruction corpus: a generator from templates + lexicon, and its reader.

Each record (one JSON line in ``data/corpus/{train,dev,test}.jsonl``) holds the
text, its sentence ``pattern``, the tokens with all three layers
(``[text, class, chunk, chunk_no, clause_no]``), the relations between the nouns
of a chunk, and the gold Command. Patterns are split between train/dev/test
(no pattern in two splits), and the test split draws its unknown objects and
places from a word list the train split never sees.
"""
from __future__ import annotations

import hashlib
import json
import random
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Optional

from interaction.command import Action, Command, Deixis, Entity, Place

from .lexicon import Lexicon, default_lexicon

CORPUS_DIR = Path(__file__).resolve().parent / "data" / "corpus"
GEN_PATH = Path(__file__).resolve().parent / "data" / "generator.json"
SPLITS = ("train", "dev", "test")

_CN = "零一二三四五六七八九"


def cn_int(n: int, liang: bool = False) -> str:
    """1..9999 in Chinese numerals (两 for a bare 2 before a measure word when ``liang``)."""
    if n == 2 and liang:
        return "两"
    if n < 10:
        return _CN[n]
    if n < 20:
        return "十" + (_CN[n % 10] if n % 10 else "")
    if n < 100:
        return _CN[n // 10] + "十" + (_CN[n % 10] if n % 10 else "")
    if n < 1000:
        rest = n % 100
        s = _CN[n // 100] + "百"
        if rest == 0:
            return s
        return s + ("零" + _CN[rest] if rest < 10 else cn_int(rest) if rest >= 20 else "一" + cn_int(rest))
    return str(n)


@dataclass
class Piece:
    """Tokens of one chunk (label ``O`` for punctuation, connectors, stop words, others)."""
    label: str
    tokens: list[tuple[str, str]]


@dataclass
class ClauseGen:
    pieces: list[Piece]
    action: Optional[Action]
    deixis: Optional[Deixis] = None
    rels: list[str] = field(default_factory=list)   # relations between consecutive nouns, in order


def _act(verb: str, **kw: Any) -> Action:
    return Action(verb=verb, **kw)


class Generator:
    """Instructions from templates; ``split`` picks the held-out vocabulary for test."""

    def __init__(self, rng: random.Random, lexicon: Lexicon, split: str):
        self.r = rng
        self.lex = lexicon
        self.g = json.loads(GEN_PATH.read_text(encoding="utf-8"))
        held = "b" if split == "test" else "a"
        self.novel_objects = self.g[f"novel_objects_{held}"]
        self.novel_containers = self.g[f"novel_containers_{held}"]
        self.novel_places = self.g[f"novel_places_{held}"]
        self.verbs = {t: spec["words"] for t, spec in lexicon.raw["verbs"].items()}
        self.places = [p for p in lexicon.places]

    def pick(self, seq):
        return seq[self.r.randrange(len(seq))]

    def chance(self, p: float) -> bool:
        return self.r.random() < p

    # ---- surface forms of values -------------------------------------------------
    def number(self, n: int, liang: bool = True) -> str:
        return str(n) if self.chance(0.5) else cn_int(n, liang)

    def distance(self) -> tuple[str, dict]:
        k = self.r.randrange(9)
        if k == 0:
            n = self.r.randint(1, 20)
            return self.number(n) + self.pick(["米", "米", "公尺"]), {"m": n}
        if k == 1:
            n = self.r.randint(1, 9)
            return cn_int(n, True) + "米半", {"m": n + 0.5}
        if k == 2:
            d = self.r.randint(1, 9)
            w = self.r.randint(0, 3)
            txt = (f"{w}.{d}米" if self.chance(0.5) else f"{cn_int(w) if w else '零'}点{_CN[d]}米")
            return txt, {"m": round(w + d / 10, 1)}
        if k == 3:
            return "半米", {"m": 0.5}
        if k == 4:
            n = self.pick([10, 20, 30, 50, 80])
            return self.number(n) + self.pick(["厘米", "公分"]), {"m": round(n / 100, 2)}
        if k == 5:
            n = self.pick([100, 200, 300, 500, 800])
            return self.number(n) + "毫米", {"m": round(n / 1000, 3)}
        if k in (6, 7):
            n = self.r.randint(1, 12)
            return self.number(n) + "步", {"steps": n}
        return self.pick(self.lex.raw["little"][:3]), {"amount": "little"}

    def angle(self) -> tuple[str, float]:
        n = self.pick([5, 10, 15, 30, 45, 60, 90, 120, 135, 180, 270])
        return self.number(n, False) + "度", n

    def duration(self) -> tuple[str, float]:
        k = self.r.randrange(4)
        if k == 0:
            return "半分钟", 30
        if k == 1:
            n = self.r.randint(1, 3)
            return cn_int(n, True) + "分钟", n * 60
        n = self.r.randint(2, 30)
        return self.number(n) + self.pick(["秒", "秒钟"]), n

    def speed_value(self) -> tuple[str, float]:
        k = self.r.randrange(4)
        n = self.pick([50, 80, 100, 120, 150, 200, 300])
        if k == 0:
            return f"每秒{self.number(n)}毫米", n
        if k == 1:
            return f"{self.number(n)}毫米每秒", n
        if k == 2:
            return f"每秒{n // 10}厘米", n
        return f"{n / 1000:g}米每秒", n

    def speed_level(self) -> tuple[str, str]:
        level = self.pick(["fast", "slow"])
        return self.pick(self.lex.raw["speed_words"][level][:8]), level

    def direction(self, kinds=("forward", "backward", "left", "right")) -> tuple[list[tuple[str, str]], str]:
        d = self.pick(list(kinds))
        word = self.pick(self.lex.raw["directions"][d][:4])
        if self.chance(0.25) and d not in ("clockwise", "counterclockwise"):
            word += "方向" if len(word) <= 2 and not word.endswith("方") else ""
        if d in ("clockwise", "counterclockwise") and self.chance(0.7):
            return [(word, "dir")], d
        return [(self.pick(["向", "往", "朝"]), "pre"), (word, "dir")], d

    # ---- nouns and places -------------------------------------------------------
    def object_name(self) -> str:
        return self.pick(self.novel_objects) if self.chance(0.3) else self.pick(self.g["objects"])

    def container(self) -> str:
        return self.pick(self.novel_containers) if self.chance(0.25) else self.pick(self.g["containers"])

    def world_place(self, rooms_only=False) -> tuple[list[tuple[str, str]], Place, list[str]]:
        """Tokens, the Place (relation to be set by the caller), relations between its nouns."""
        cands = [p for p in self.places if p.category == "room"] if rooms_only else self.places
        e = self.pick(cands)
        toks: list[tuple[str, str]] = []
        rels: list[str] = []
        container: list[str] = []
        if e.category == "room":
            code = e.name
            up = code.upper() if self.chance(0.3) else code
            form = self.r.randrange(5)
            surface = [f"{up}房间", f"房间{up}", f"{up}室", up, f"{up}号房间"][form]
            if e.aliases and self.chance(0.3):
                surface = self.pick(e.aliases)
                name = surface
            else:
                name = code
        else:
            surface = self.pick(e.names) if self.chance(0.3) else e.name
            name = surface
            if name[-1] in "里内中" and self.lex.place_kind(name[:-1]) != "object":
                name = name[:-1]
            for w in self.lex.no_object:       # 室内环境: 环境 names nothing (spec rule 7)
                if name.endswith(w) and len(name) > len(w):
                    name = name[:-len(w)]
        if e.in_ and self.chance(0.35):
            outer = self.pick([e.in_[0]])
            toks.append((outer, "dis_g"))
            if self.chance(0.5):
                toks.append(("的", "o"))
            rels.append("former_modifies_latter")
            container = [outer]
        cls = "dis_s" if e.kind == "indoor" else "dis_g"
        toks.append((surface, cls))
        return toks, Place(name=name, kind=e.kind, in_=container), rels

    def novel_place(self) -> tuple[list[tuple[str, str]], Place, list[str]]:
        n = self.pick(self.novel_places)
        kind = self.lex.place_kind(n)
        return [(n, "dis_s" if kind == "indoor" else "dis_g")], Place(name=n, kind=kind), []

    def place(self, rooms_only=False):
        if not rooms_only and self.chance(0.15):
            return self.novel_place()
        return self.world_place(rooms_only)

    def entity(self, dem_ok=True, located_ok=True):
        """Tokens, Entity, deixis, relations for an object phrase (那边的电线, a306房间里的危险品)."""
        name = self.object_name()
        k = self.r.randrange(10)
        if dem_ok and k < 2:
            dem = self.pick(["那个", "这个", "那根", "那边", "那里", "这边"])
            toks = [(dem, "dem")] + ([("的", "o")] if dem in ("那边", "那里", "这边") else []) + [(name, "obj")]
            return toks, Entity(name=name), Deixis(dem, "adjective"), []
        if located_ok and k < 4:
            if self.chance(0.5):
                ptoks, pl, rels = self.world_place()
                loc = self.pick(["里", "里面", "中", "内"]) if pl.kind == "indoor" else ""
                rel = "in"
            else:
                surf = self.pick(self.g["surfaces"] + self.g["containers"][:4])
                ptoks, pl, rels = [(surf, "obj")], Place(name=surf, kind="object"), []
                loc, rel = self.pick([("上", "on"), ("上面", "on"), ("旁边", "beside"), ("里", "in"), ("下面", "under")])
            pl.relation = rel
            toks = ptoks + ([(loc, "loc")] if loc else []) + [("的", "o"), (name, "obj")]
            return toks, Entity(name=name, at=pl), None, rels + ["former_modifies_latter"]
        if k == 5:
            d = self.pick(["left", "right", "forward", "backward"])
            word = self.pick(self.lex.raw["directions"][d][1:4])
            return [(word, "dir"), ("的", "o"), (name, "obj")], Entity(name=name, dir=d), None, []
        if k == 4 and located_ok:
            other = self.object_name()
            if other != name:
                conj = self.pick(["和", "或", "与"])
                return ([(name, "obj"), (conj, "o"), (other, "obj")], Entity(name=f"{name}{conj}{other}"),
                        None, ["juxtaposed"])
        return [(name, "obj")], Entity(name=name), None, []

    # ---- clause templates: each returns a ClauseGen ------------------------------
    def verb(self, vtype: str, exclude=()) -> str:
        return self.pick([w for w in self.verbs[vtype][:10] if w not in exclude and len(w) > 1]
                         or self.verbs[vtype])

    def t_move_dir(self) -> ClauseGen:
        dtoks, d = self.direction(("forward", "backward", "left", "right", "north", "south", "east",
                                   "west", "northeast", "southeast", "southwest", "northwest"))
        pieces = [Piece("DIR", dtoks)]
        a = _act("Move", direction=d)
        if self.chance(0.4):
            w, lv = self.speed_level()
            pieces.append(Piece("VE", [(w, "ve")]))
            a.speed = {"level": lv}
        pieces.append(Piece("V", [(self.pick(["走", "移动", "行走", "前进" if d == "forward" else "走", "走", "跑", "挪动"]), "v1")]))
        if self.chance(0.75):
            txt, dist = self.distance()
            pieces.append(Piece("DIS", [(txt, "dis")]))
            a.distance = dist
        return ClauseGen(pieces, a)

    def t_move_speedvalue(self) -> ClauseGen:
        txt, v = self.speed_value()
        dtoks, d = self.direction(("forward", "left", "right", "southeast", "north", "west"))
        pieces = [Piece("VE", [("以", "pre"), (txt, "ve"), ("的速度", "o")]), Piece("DIR", dtoks),
                  Piece("V", [(self.pick(["移动", "走", "行进"]), "v1")])]
        a = _act("Move", direction=d, speed={"mm_s": v})
        if self.chance(0.7):
            dt, dist = self.distance()
            pieces.append(Piece("DIS", [(dt, "dis")]))
            a.distance = dist
        return ClauseGen(pieces, a)

    def t_forward_back(self) -> ClauseGen:
        if self.chance(0.5):
            pieces = [Piece("V", [(self.pick(["前进", "往前走", "向前进"]) if False else "前进", "v1")])]
            a = _act("Move", direction="forward")
        else:
            w = self.pick(["后退", "退后", "倒退", "后撤"])
            pieces = [Piece("V", [(w, "v1")])]
            a = _act("MoveBack", direction="backward")
        if self.chance(0.3):
            w, lv = self.speed_level()
            pieces.insert(0, Piece("VE", [(w, "ve")]))
            a.speed = {"level": lv}
        if self.chance(0.7):
            dt, dist = self.distance()
            pieces.append(Piece("DIS", [(dt, "dis")]))
            a.distance = dist
        return ClauseGen(pieces, a)

    def t_gait_move(self) -> ClauseGen:
        g = self.pick(["3+3", "2+4", "1+5"])
        surf = self.pick([g + self.pick(["步态", "步态", ""]), self.pick(self.lex.raw["gaits"][g][:3])])
        pieces = [Piece("BT", [(self.pick(["用", "以", "采用"]), "pre"), (surf, "fb")])]
        a = _act("Move", gait=g)
        if self.chance(0.5):
            dtoks, d = self.direction()
            pieces.append(Piece("DIR", dtoks))
            pieces.append(Piece("V", [(self.pick(["走", "移动"]), "v1")]))
            a.direction = d
        else:
            pieces.append(Piece("V", [("前进", "v1")]))
            a.direction = "forward"
        if self.chance(0.5):
            dt, dist = self.distance()
            pieces.append(Piece("DIS", [(dt, "dis")]))
            a.distance = dist
        return ClauseGen(pieces, a)

    def t_goto(self) -> ClauseGen:
        ptoks, pl, rels = self.place()
        pl.relation = "to"
        pieces = []
        a = _act("Move", target=pl)
        if self.chance(0.3):
            w, lv = self.speed_level()
            pieces.append(Piece("VE", [(w, "ve")]))
            a.speed = {"level": lv}
        k = self.r.randrange(4)
        if k == 0:
            pieces += [Piece("V", [("到", "v1")]), Piece("DIS", ptoks), Piece("V", [("去", "v1")])]
        else:
            pieces += [Piece("V", [(self.pick(["去", "前往", "走到", "到达", "移动到" if False else "去", "赶往"]), "v1")]),
                       Piece("DIS", ptoks)]
        return ClauseGen(pieces, a, rels=rels)

    def t_go_beside(self) -> ClauseGen:
        surf = self.pick(self.g["surfaces"] + self.g["containers"][:3])
        loc, rel = self.pick([("旁边", "beside"), ("附近", "beside"), ("上", "on"), ("下面", "under")])
        pieces = [Piece("V", [(self.pick(["走到", "去", "移动到" if False else "到"]), "v1")]),
                  Piece("DIS", [(surf, "obj"), (loc, "loc")])]
        return ClauseGen(pieces, _act("Move", target=Place(surf, "object", rel)))

    def t_until(self) -> ClauseGen:
        dtoks, d = self.direction(("forward", "left", "right"))
        ptoks, pl, rels = self.place()
        pl.relation = "to"
        pieces = [Piece("DIR", dtoks), Piece("V", [(self.pick(["走", "移动", "前进"]), "v1")])]
        if self.chance(0.4):
            pieces += [Piece("DIS", [(self.pick(["直到", "直至"]), "pre")]),
                       Piece("V", [(self.pick(["到达", "走到", "抵达", "到"]), "v1")]), Piece("DIS", ptoks)]
        else:
            pieces.append(Piece("DIS", [(self.pick(["直到", "一直到", "直至"]), "pre")] + ptoks))
        return ClauseGen(pieces, _act("Move", direction=d, target=pl), rels=rels)

    def t_enter(self) -> ClauseGen:
        ptoks, pl, rels = self.place(rooms_only=self.chance(0.7))
        pl.relation = "into"
        return ClauseGen([Piece("V", [(self.pick(["进入", "走进", "进到", "走入"]), "v1")]),
                          Piece("DIS", ptoks)], _act("MoveIn", target=pl), rels=rels)

    def t_leave(self) -> ClauseGen:
        ptoks, pl, rels = self.place()
        pl.relation = "from"
        return ClauseGen([Piece("V", [(self.pick(["离开", "撤离", "走出", "撤出"]), "v1")]),
                          Piece("DIS", ptoks)], _act("Leave", target=pl), rels=rels)

    def t_turn(self) -> ClauseGen:
        k = self.r.randrange(4)
        a = _act("Turn")
        pieces: list[Piece] = []
        if self.chance(0.2):
            pieces.append(Piece("USE", [(self.pick(["机身", "身体", "躯干"]), "use")]))
            a.use = "body"
        if k == 0:
            d = self.pick(["left", "right"])
            w = {"left": "左转", "right": "右转"}[d]
            if self.chance(0.5):
                pieces.append(Piece("DIR", [(self.pick(["向", "往"]), "pre")]))
            pieces.append(Piece("V", [(w, "v1")]))
        elif k == 1:
            dtoks, d = self.direction(("clockwise", "counterclockwise"))
            pieces += [Piece("DIR", dtoks), Piece("V", [(self.pick(["旋转", "转", "转动"]), "v1")])]
        else:
            dtoks, d = self.direction(("left", "right", "clockwise", "counterclockwise"))
            pieces += [Piece("DIR", dtoks), Piece("V", [(self.pick(["转", "旋转", "转动"]), "v1")])]
        a.direction = d
        if self.chance(0.6):
            txt, ang = self.angle()
            pieces.append(Piece("DIR", [(txt, "ang")]))
            a.angle_deg = ang
        return ClauseGen(pieces, a)

    def t_turnaround(self) -> ClauseGen:
        return ClauseGen([Piece("V", [(self.pick(["转身", "掉头", "向后转", "调头"]), "v1")])],
                         _act("TurnAround"))

    def use_word(self, limbs_only=False) -> tuple[str, str]:
        if self.chance(0.3):
            n = self.r.randint(1, 6)
            return self.pick([f"{self.number(n, False)}号腿", f"第{cn_int(n)}条腿"]), f"leg_{n}"
        u = self.pick(["left_limb", "right_limb"] if limbs_only else
                      ["left_limb", "right_limb", "left_limb", "clamp", "speculum", "scissors"])
        return self.pick(self.lex.raw["uses"][u][:4]), u

    def t_limb(self) -> ClauseGen:
        vtype = self.pick(["PutUp", "PutDown", "TakeBack", "Stretch", "PutUp"])
        w, u = self.use_word(limbs_only=vtype in ("PutUp", "PutDown"))
        verb = self.pick({"PutUp": ["抬起", "举起", "抬高"], "PutDown": ["放下", "放低"],
                          "TakeBack": ["收回", "缩回"], "Stretch": ["伸出", "伸直"]}[vtype])
        a = _act(vtype, use=u)
        if self.chance(0.3):
            pieces = [Piece("USE", [(w, "use")]), Piece("V", [(verb, "v1")])]
        else:
            pieces = [Piece("V", [(verb, "v1")]), Piece("USE", [(w, "use")])]
        if vtype in ("PutUp", "PutDown") and self.chance(0.3):
            dt, dist = self.distance()
            if "m" in dist:
                pieces.append(Piece("DIS", [(dt, "dis")]))
                a.distance = dist
        return ClauseGen(pieces, a)

    def t_keep(self) -> ClauseGen:
        txt, s = self.duration()
        return ClauseGen([Piece("V", [(self.pick(["保持", "维持", "停留"]), "v1")]), Piece("DIS", [(txt, "t")])],
                         _act("Keep", duration_s=s))

    def t_stretch_into(self) -> ClauseGen:
        tool = self.pick(["speculum", "left_limb", "right_limb", "clamp"])
        tw = self.pick(self.lex.raw["uses"][tool][:3])
        gap = self.pick(self.g["gaps"] + self.novel_containers[:1])
        pieces = [Piece("USE", [(self.pick(["把", "将"]), "pre"), (tw, "use")])]
        a = _act("Stretch", use=tool, target=Place(gap, "object", "into"))
        if self.chance(0.5):
            w, lv = self.speed_level()
            pieces.append(Piece("VE", [(w, "ve")]))
            a.speed = {"level": lv}
        pieces += [Piece("V", [(self.pick(["伸进", "伸入", "插进", "伸到"]), "v1")]), Piece("DIS", [(gap, "obj")])]
        if self.chance(0.3):
            pieces[-1].tokens.append((self.pick(["里", "中"]), "loc"))
        return ClauseGen(pieces, a)

    def t_manip(self) -> ClauseGen:
        vtype = self.pick(["Clamp", "Cut", "PickUp", "Clamp", "Cut", "PickUp", "PutDown"])
        verb = self.pick({"Clamp": ["夹住", "夹紧", "夹起"], "Cut": ["剪断", "切断", "剪开", "剪"],
                          "PickUp": ["拿起", "捡起", "抓起", "拾起"], "PutDown": ["放下"]}[vtype])
        etoks, ent, dx, rels = self.entity()
        a = _act(vtype, object=ent)
        pieces = []
        if self.chance(0.35):
            tool = {"Clamp": "clamp", "Cut": "scissors", "PickUp": self.pick(["clamp", "left_limb", "right_limb"]),
                    "PutDown": "right_limb"}[vtype]
            pieces.append(Piece("USE", [(self.pick(["用", "使用"]), "pre"),
                                        (self.pick(self.lex.raw["uses"][tool][:3]), "use")]))
            a.use = tool
        if self.chance(0.2):
            w, lv = self.speed_level()
            pieces.append(Piece("VE", [(w, "ve")]))
            a.speed = {"level": lv}
        pieces += [Piece("V", [(verb, "v1")]), Piece("OBJ", etoks)]
        return ClauseGen(pieces, a, dx, rels)

    def t_loosen(self) -> ClauseGen:
        tool = self.pick(["clamp", "clamp", "left_limb", "right_limb"])
        return ClauseGen([Piece("V", [(self.pick(["张开", "松开", "打开", "放开"]), "v1")]),
                          Piece("USE", [(self.pick(self.lex.raw["uses"][tool][:3]), "use")])],
                         _act("Loosen", use=tool))

    def t_put_into(self) -> ClauseGen:
        etoks, ent, dx, rels = self.entity()
        c = self.container()
        loc, rel = self.pick([("", "into"), ("里", "into"), ("中", "into"), ("", "into")])
        verb = self.pick(["放进", "放入", "装进", "放到"])
        if verb == "放到" and not loc:
            rel = "to"      # spec: into only for 放进/放入/装进 or …里/…中
        if self.chance(0.2):
            c = self.pick(self.g["surfaces"])
            verb, loc, rel = self.pick(["放到", "放在"]), "上", "on"
        pieces = [Piece("OBJ", [(self.pick(["把", "将"]), "pre")] + etoks)]
        a = _act("Take", object=ent, target=Place(c, "object", rel))
        if self.chance(0.4):
            w, lv = self.speed_level()
            pieces.append(Piece("VE", [(w, "ve")]))
            a.speed = {"level": lv}
        pieces += [Piece("V", [(verb, "v1")]), Piece("DIS", [(c, "obj")] + ([(loc, "loc")] if loc else []))]
        return ClauseGen(pieces, a, dx, rels)

    def t_take_out(self) -> ClauseGen:
        c = self.container()
        name = self.object_name()
        pieces = [Piece("DIS", [("从", "pre"), (c, "obj"), (self.pick(["里", "中", "里面"]), "loc")]),
                  Piece("V", [(self.pick(["取出", "拿出", "掏出"]), "v1")]), Piece("OBJ", [(name, "obj")])]
        return ClauseGen(pieces, _act("TakeOut", object=Entity(name), target=Place(c, "object", "from")))

    def t_observe(self) -> ClauseGen:
        k = self.r.randrange(6)
        verb = self.pick(["检查", "查看", "观察", "侦察", "看看", "检测", "巡查"])
        a = _act("Observe")
        pieces: list[Piece] = []
        dx, rels = None, []
        if self.chance(0.25):
            w, lv = self.speed_level()
            pieces.append(Piece("VE", [(w, "ve")]))
            a.speed = {"level": lv}
        pieces.append(Piece("V", [(verb, "v1")]))
        if k <= 1:
            ptoks, pl, rels = self.place()
            pl.relation = "in"
            ob = self.pick(self.g["observables"])
            pieces += [Piece("DIS", ptoks), Piece("O", [(self.pick(["有没有", "是否有", "有无"]), "ex")]),
                       Piece("OBJ", [(ob, "obj")])]
            a.target, a.object = pl, Entity(ob)
        elif k == 2:
            ptoks, pl, rels = self.place()
            pl.relation = "in"
            if self.chance(0.25) and not pl.in_:
                qtoks, ql, _ = self.world_place()
                if not ql.in_ and ql.name != pl.name:
                    conj = self.pick(["和", "与", "或"])
                    ptoks = ptoks + [(conj, "o")] + qtoks
                    pl = Place(f"{pl.name}{conj}{ql.name}", ql.kind, "in")
                    rels = ["juxtaposed"]
            pieces.append(Piece("DIS", ptoks))
            if self.chance(0.6):
                pieces.append(Piece("O", [(self.pick(["情况", "状况", "环境"]), "o")]))
            a.target = pl
        elif k == 3:
            dem = self.pick(["那边", "那里", "这里", "那儿"])
            pieces.append(Piece("DIR", [(dem, "dem")]))
            dx = Deixis(dem, "pronoun")
            if self.chance(0.7):
                ob = self.pick(self.g["observables"])
                pieces += [Piece("O", [(self.pick(["有没有", "是否有"]), "ex")]), Piece("OBJ", [(ob, "obj")])]
                a.object = Entity(ob)
        elif k == 4:
            ob = self.pick(self.g["observables"])
            pieces += [Piece("O", [(self.pick(["有没有", "是否有"]), "ex")]), Piece("OBJ", [(ob, "obj")])]
            a.object = Entity(ob)
        else:
            etoks, ent, dx, rels = self.entity(dem_ok=True)
            pieces.append(Piece("OBJ", etoks))
            a.object = ent
        return ClauseGen(pieces, a, dx, rels)

    def t_go_there(self) -> ClauseGen:
        dem = self.pick(["那边", "那里", "那儿", "这边", "那个地方"])
        pieces = [Piece("V", [(self.pick(["去", "过去", "走到", "到"]), "v1")]), Piece("DIR", [(dem, "dem")])]
        if self.chance(0.3):
            pieces = [Piece("DIR", [(self.pick(["往", "向", "朝"]), "pre"), (dem, "dem")]),
                      Piece("V", [(self.pick(["走", "移动"]), "v1")])]
        return ClauseGen(pieces, _act("Move"), Deixis(dem, "pronoun"))

    def t_stop(self) -> ClauseGen:
        return ClauseGen([Piece("V", [(self.pick(self.verbs["Stop"][:12]), "v2")])], _act("Stop"))

    def t_speed(self) -> ClauseGen:
        vt = self.pick(["IncreaseSpeed", "ReduceSpeed"])
        return ClauseGen([Piece("V", [(self.pick(self.verbs[vt][:9]), "v2")])], _act(vt))

    def t_speed_to(self) -> ClauseGen:
        vt = self.pick(["IncreaseSpeedTo", "ReduceSpeedTo"])
        txt, v = self.speed_value()
        return ClauseGen([Piece("V", [(self.pick(self.verbs[vt][:6]), "v2")]), Piece("VE", [(txt, "ve")])],
                         _act(vt, speed={"mm_s": v}))

    def t_change(self) -> ClauseGen:
        g = self.pick(["3+3", "2+4", "1+5"])
        surf = self.pick([g + self.pick(["步态", "步态", "的步态"]), self.pick(self.lex.raw["gaits"][g][:3])])
        toks = [(surf, "fb")]
        if surf.endswith("的步态"):
            toks = [(surf[:-3], "fb"), ("的步态", "o")]
        return ClauseGen([Piece("V", [(self.pick(["切换到", "换成", "改用", "切换成" if False else "切到", "换到"]), "v2")]),
                          Piece("BT", toks)], _act("Change", gait=g))

    def t_fetch(self) -> ClauseGen:
        """去a306房间拿易燃物: one clause of text, two actions (spec rule 6)."""
        go = self.t_goto()
        name = self.object_name()
        go.pieces += [Piece("V", [(self.pick(["拿", "取", "捡", "拿起"]), "v1")]), Piece("OBJ", [(name, "obj")])]
        go.action = [go.action, _act("PickUp", object=Entity(name))]      # type: ignore[assignment]
        return go


SINGLE = ["t_move_dir", "t_move_speedvalue", "t_forward_back", "t_gait_move", "t_goto", "t_go_beside",
          "t_until", "t_enter", "t_leave", "t_turn", "t_turnaround", "t_limb", "t_keep", "t_stretch_into",
          "t_manip", "t_loosen", "t_put_into", "t_take_out", "t_observe", "t_go_there", "t_stop",
          "t_speed", "t_speed_to", "t_change", "t_fetch"]
# Templates that chain after another clause naturally (the second clause of a compound).
SECOND = ["t_move_dir", "t_forward_back", "t_turn", "t_turnaround", "t_keep", "t_limb", "t_manip",
          "t_put_into", "t_observe", "t_goto", "t_enter", "t_stretch_into", "t_loosen"]
JOINERS = [("，然后", ["，", "然后"]), ("然后", ["然后"]), ("，", ["，"]), ("，再", ["，", "再"]),
           ("再", ["再"]), ("，接着", ["，", "接着"]), ("", []), (" ", [" "]), ("。然后", ["。", "然后"]),
           ("，之后", ["，", "之后"])]


def _split_of(pattern: str) -> str:
    h = int(hashlib.sha1(pattern.encode()).hexdigest(), 16) % 100
    return "train" if h < 64 else "dev" if h < 76 else "test"


def _ellipsis_second(g: Generator, first: ClauseGen) -> Optional[ClauseGen]:
    """抬起左手…，然后放下 / 夹住电线然后剪断: a second limb clause that omits use/object."""
    a = first.action
    if isinstance(a, list) or a is None:
        return None
    if a.verb == "PutUp" and a.use:
        w = g.pick(["放下", "放低", "收回"])
        return ClauseGen([Piece("V", [(w, "v1")])],
                         _act({"放下": "PutDown", "放低": "PutDown", "收回": "TakeBack"}[w], use=a.use))
    if a.verb in ("Clamp", "PickUp") and a.object:
        verb, vt = g.pick([("剪断", "Cut"), ("放下", "PutDown"), ("剪开", "Cut")])
        return ClauseGen([Piece("V", [(verb, "v1")])], _act(vt, use=a.use, object=a.object))
    return None


def generate(n_per_split: dict[str, int], seed: int = 13, lexicon: Optional[Lexicon] = None
             ) -> dict[str, list[dict]]:
    """Annotated records per split; deterministic for a seed."""
    lex = lexicon or default_lexicon()
    out: dict[str, list[dict]] = {s: [] for s in SPLITS}
    rng = random.Random(seed)
    gens = {s: Generator(random.Random(seed + i), lex, s) for i, s in enumerate(SPLITS)}
    guard = 0
    while any(len(out[s]) < n_per_split[s] for s in SPLITS) and guard < 200000:
        guard += 1
        k = rng.random()
        if k < 0.45:
            names = [rng.choice(SINGLE)]
        elif k < 0.85:
            names = [rng.choice(SINGLE), rng.choice(SECOND)]
        elif k < 0.93:
            names = [rng.choice(SINGLE), "ellipsis"]
        else:
            names = ["chitchat"]
        joiner = rng.choice(JOINERS) if len(names) > 1 else ("", [])
        if names[0] == "t_speed" and len(names) > 1 and not joiner[0].strip():
            joiner = JOINERS[2]     # 慢一点转身 is one action; a separate 慢一点 needs a pause
        pattern = "+".join(n[2:] if n.startswith("t_") else n for n in names)
        if len(names) > 1:
            pattern += "|" + ("punct" if joiner[0].startswith(("，", "。")) else
                              "conj" if joiner[0].strip() else "none")
        split = _split_of(pattern)
        if len(out[split]) >= n_per_split[split]:
            continue
        rec = _record(gens[split], names, joiner[1], pattern, rng)
        if rec is not None:
            out[split].append(rec)
    return out


def _record(g: Generator, names: list[str], joiner: list[str], pattern: str,
            rng: random.Random) -> Optional[dict]:
    if names == ["chitchat"]:
        text = g.pick(g.g["chitchat"] + g.g["mode_phrases"])
        return {"text": text, "pattern": pattern, "tokens": [[text, "o", "O", -1, -1]], "relations": [],
                "command": Command(text=text, error="no_action").to_json()}
    clauses: list[ClauseGen] = []
    for nm in names:
        if nm == "ellipsis":
            c = _ellipsis_second(g, clauses[-1])
            if c is None:
                return None
        else:
            c = getattr(g, nm)()
        clauses.append(c)
    tokens: list[list] = []
    if g.chance(0.3):
        tokens.append([g.pick(["请", "麻烦", "帮我", "请你", "麻烦你"]), "stop", "O", -1, -1])
    chunk_no, clause_no = 0, 0
    actions: list[Action] = []
    deixis, rels = None, []
    for ci, c in enumerate(clauses):
        if ci:
            for j in joiner:
                tokens.append([j, "wj" if j in "，。 ," else "cj", "O", -1, -1])
        acts = c.action if isinstance(c.action, list) else [c.action]
        # t_fetch: two actions, split at the second verb (clause boundary inside the text).
        second_verb = None
        if len(acts) == 2:
            vs = [i for i, p in enumerate(c.pieces) if p.label == "V"]
            second_verb = vs[-1]
        for pi, p in enumerate(c.pieces):
            if pi == second_verb:
                clause_no += 1
            for t, cls in p.tokens:
                tokens.append([t, cls, p.label, chunk_no if p.label != "O" else -1, clause_no])
            chunk_no += 1
            if p.label == "V" and g.chance(0.08) and pi == len(c.pieces) - 1:
                tokens.append(["一下", "stop", "O", -1, -1])
        clause_no += 1
        actions.extend(acts)
        if c.deixis is not None and deixis is None:
            deixis = c.deixis
        rels.extend(c.rels)
    if g.chance(0.2):
        tokens.append([g.pick(["吧", "。", "！", "。"]), "stop" if g.r.random() < 0.5 else "wj", "O", -1, -1])
        if tokens[-1][0] in "。！":
            tokens[-1][1] = "wj"
        else:
            tokens[-1][1] = "stop"
    text = "".join(t[0] for t in tokens)
    cmd = Command(text=text, actions=actions, deixis=deixis)
    cmd.needs = gold_needs(cmd, clauses)
    _gold_ellipsis(cmd)
    return {"text": text, "pattern": pattern, "tokens": tokens, "relations": rels, "command": cmd.to_json()}


def _gold_ellipsis(cmd: Command) -> None:
    from interaction.command import LIMB_VERBS, OBJECT_ELLIPSIS_VERBS
    for prev, a in zip(cmd.actions, cmd.actions[1:]):
        if a.verb in LIMB_VERBS and prev.verb in LIMB_VERBS and a.use is None:
            a.use = prev.use
        if a.verb in OBJECT_ELLIPSIS_VERBS and a.object is None and prev.object is not None:
            a.object = prev.object


def gold_needs(cmd: Command, clauses: list[ClauseGen]) -> list[str]:
    """Spec rule 9 over the generated actions (written independently of the parser's frames)."""
    needs: list[str] = []
    k = 0
    for c in clauses:
        acts = c.action if isinstance(c.action, list) else [c.action]
        if c.deixis is not None and c.deixis is cmd.deixis:
            a = acts[0]
            if c.deixis.pos == "pronoun" and a.direction is None:
                needs.append("direction")
            elif c.deixis.pos == "adjective":
                needs.append("object.dir" if a.object is not None and a.object.dir is None else "target.dir")
        k += len(acts)
    for a in cmd.actions:
        slot = None
        if a.verb == "Move" and a.direction is None and a.target is None and a.distance is None:
            slot = "direction"
        elif a.verb == "MoveIn" and a.direction is None and a.target is None and a.distance is None:
            slot = "target"
        elif a.verb == "Turn" and a.direction is None:
            slot = "direction"
        elif a.verb in ("Cut", "Clamp", "PickUp") and a.object is None:
            slot = "object"
        if slot and slot not in needs:
            needs.append(slot)
    return needs


def write_corpus(out: Optional[str] = None, sizes: Optional[dict[str, int]] = None) -> dict[str, int]:
    """Regenerate ``data/corpus/*.jsonl`` (or ``out``); returns the record count per split."""
    d = Path(out) if out else CORPUS_DIR
    d.mkdir(parents=True, exist_ok=True)
    data = generate(sizes or {"train": 2000, "dev": 400, "test": 600})
    for s, recs in data.items():
        with (d / f"{s}.jsonl").open("w", encoding="utf-8") as f:
            for r in recs:
                f.write(json.dumps(r, ensure_ascii=False) + "\n")
    return {s: len(r) for s, r in data.items()}


def read_corpus(split: str, corpus_dir: Optional[Path] = None) -> list[dict]:
    """The records of one split."""
    p = Path(corpus_dir or CORPUS_DIR) / f"{split}.jsonl"
    return [json.loads(line) for line in p.read_text(encoding="utf-8").splitlines() if line.strip()]
