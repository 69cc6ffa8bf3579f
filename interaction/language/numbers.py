"""Chinese and Arabic numerals and the quantities built from them (spec rule 1 and 2).

``find_quantities`` scans normalised text for distances, durations, angles,
speeds, leg numbers and gaits; each hit is a ``Quantity`` with its class
(the layer-1 class it will carry) and its normalised value.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any, Optional

_DIGITS = {"零": 0, "〇": 0, "一": 1, "二": 2, "两": 2, "俩": 2, "三": 3, "四": 4, "五": 5,
           "六": 6, "七": 7, "八": 8, "九": 9}
_UNITS = {"十": 10, "百": 100, "千": 1000, "万": 10000}

CN_INT = "[零〇一二两俩三四五六七八九十百千万]+"
CN_NUM = f"(?:{CN_INT}(?:点[零〇一二三四五六七八九]+)?)"
AR_NUM = r"(?:\d+(?:\.\d+)?)"
NUM = f"(?:{AR_NUM}|{CN_NUM}|半)"
# A measure may be a fraction (三分之一米, 四分之一圈, 百分之五十, 1/3米), two neighbouring digits
# (两三米, 三四步, 七八十厘米: "two or three", never 23 or 34), or a range (三到五米, 3-5米,
# 两到三秒). A range or a pair is read as its lower end: the robot never goes further, turns
# further or waits longer than the operator allowed, and can be told to go on.
CN_FRAC = f"(?:{CN_INT}分之{CN_NUM})"
AR_FRAC = r"(?:\d+/\d+)"
CN_PAIR = "(?:一两|两三|二三|三四|四五|五六|六七|七八|八九)[十百千万]?"
# 十几米, 几十厘米, 二十几秒, 几步 ("some"), 九十多度, 十多米 ("and more"), 十来米 ("or so"):
# also their lower end
CN_SOME = f"(?:[一二两三四五六七八九]?十几|几[十百千]|几|{CN_INT}[多来])"
_ONE = f"(?:{AR_FRAC}|{AR_NUM}|{CN_FRAC}|{CN_PAIR}|{CN_SOME}|{CN_NUM}|半)"
RANGE_SEP = "(?:到|至|或者|或|~|-)"
MEASURE = f"(?:{_ONE}(?:{RANGE_SEP}{_ONE})?)"


def cn_int(s: str) -> Optional[int]:
    """Value of a Chinese integer numeral (``三十五``, ``两百``, ``一零五``), or None. A digit
    right after 百, 千 or 万 counts in the next place down, as it is said: 一百五 = 150,
    一千二 = 1200, 三万五 = 35000; 一百零五 = 105."""
    if not s:
        return None
    if all(c in _DIGITS for c in s):
        if len(s) == 1:
            return _DIGITS[s]
        return int("".join(str(_DIGITS[c]) for c in s))  # digit-by-digit reading: 一零五 = 105
    total, section, digit = 0, 0, None
    last_unit, zero = None, False
    for c in s:
        if c in "零〇":
            zero = True         # 一百零五: the zero only marks an empty place
            continue
        if c in _DIGITS:
            if digit is not None:
                return None
            digit = _DIGITS[c]
        elif c in _UNITS:
            u = _UNITS[c]
            if u == 10000:
                total = (total + section + (digit or 0)) * u
                section, digit = 0, None
            else:
                section += (1 if digit is None else digit) * u
                digit = None
            last_unit, zero = u, False
        else:
            return None
    if digit is not None and last_unit is not None and last_unit >= 100 and not zero:
        digit *= last_unit // 10
    return total + section + (digit or 0)


def parse_number(s: str) -> Optional[float]:
    """Value of an Arabic or Chinese numeral, decimals (``零点五``) and ``半`` included."""
    s = s.strip()
    if not s:
        return None
    if s == "半":
        return 0.5
    if re.fullmatch(AR_NUM, s):
        return float(s)
    if "点" in s:
        whole, frac = s.split("点", 1)
        w = cn_int(whole) if whole else 0
        if w is None or not frac or any(c not in _DIGITS for c in frac):
            return None
        return float(f"{w}." + "".join(str(_DIGITS[c]) for c in frac))
    v = cn_int(s)
    return None if v is None else float(v)


def parse_measure(s: str) -> Optional[float]:
    """Value of a ``MEASURE``: a number, a fraction (``三分之一`` = 1/3, ``百分之五十`` = 0.5,
    ``1/3``), or the lower end of a pair of neighbouring digits (``两三`` = 2, ``七八十`` = 70) or
    of a range (``三到五`` = 3, ``3-5`` = 3)."""
    parts = re.split(RANGE_SEP, s.strip())
    if len(parts) > 2:
        return None
    if len(parts) == 2 and re.fullmatch("[一二两三四五六七八九]", parts[0]) \
            and re.fullmatch("[一二两三四五六七八九][十百千万]", parts[1]) and _DIGITS[parts[0]] < _DIGITS[parts[1][0]]:
        parts[0] += parts[1][1]      # 一到两百 is 100 to 200: the bare digit shares the unit
    values = [_one(p) for p in parts]
    if any(v is None for v in values):
        return None
    return min(values)


def _one(s: str) -> Optional[float]:
    m = re.fullmatch(r"(\d+)/(\d+)", s)
    if m:
        return int(m.group(1)) / int(m.group(2)) if int(m.group(2)) else None
    if "分之" in s:
        den, num = s.split("分之", 1)
        d, n = cn_int(den), parse_number(num)
        return n / d if d and n is not None else None
    if re.fullmatch(CN_PAIR, s):
        low = _DIGITS[s[0]]
        return float(low * _UNITS[s[2]]) if len(s) == 3 else float(low)
    if s.endswith(("多", "来")) and len(s) > 1:    # 九十多, 十来: ninety-odd, ten or so
        return parse_number(s[:-1])
    if "几" in s:
        # the smallest it may be: 几 alone is "a few" (two), 几十 twenty, 十几 eleven
        s = "两" if s == "几" else s.replace("几", "二") if s.startswith("几") else s.replace("几", "一")
    return parse_number(s)


def collapse_ranges(text: str) -> str:
    """A range as ``MEASURE`` reads it: ``三米到五米`` → ``三到五米`` (the unit said twice), and
    ``3~5米`` / ``3-5米`` / ``2、3米`` → ``3到5米`` / ``2到3米`` (a tilde or list comma would
    otherwise break the clause). 走三米到门口 keeps its 到: no number and unit follow it."""
    digits = "0-9.零〇一二两俩三四五六七八九十百千万点半"
    units = f"{_LEN_RE}|{_TIME_RE}|度|步|圈"
    text = re.sub(f"(?<=[{digits}])\\s*[~〜—–-]\\s*(?=[0-9零〇一二两俩三四五六七八九十半])", "到", text)
    # a list comma only before a number with its unit: 去306、307房间 lists two rooms
    text = re.sub(f"(?<=[{digits}])、(?=[{digits}]+(?:{units}))", "到", text)
    return re.sub(f"(?<=[{digits}])({units})(到|至)(?=[{digits}]+\\1)", r"\2", text)


def clean(x: float) -> Any:
    """5.0 → 5, 0.30000000000000004 → 0.3: the spec's examples print plain numbers."""
    x = round(x, 6)
    return int(x) if float(x).is_integer() else x


@dataclass
class Quantity:
    start: int
    end: int
    cls: str          # dis | t | ang | ve | use | fb | dis_s (a floor: 三楼)
    value: Any        # {"m": ..} / seconds / degrees / {"mm_s": ..} / "leg_3" / "3+3"


_LEN = {"米": 1.0, "公尺": 1.0, "m": 1.0, "厘米": 0.01, "公分": 0.01, "cm": 0.01, "毫米": 0.001,
        "mm": 0.001, "分米": 0.1, "公里": 1000.0, "千米": 1000.0, "km": 1000.0}
_LEN_RE = "公尺|厘米|公分|毫米|分米|公里|千米|米|cm|mm|km|m"
_TIME = {"秒钟": 1.0, "秒": 1.0, "s": 1.0, "分钟": 60.0, "分": 60.0, "min": 60.0, "小时": 3600.0,
         "钟头": 3600.0, "h": 3600.0}
_TIME_RE = "秒钟|秒|分钟|钟头|小时|min|s|h"
_SPEED_LEN = "毫米|厘米|米|mm|cm|m"
_PER_S = "每秒钟|每秒|/秒|/s|每一秒"

# 加速到一百五, 减速到50: a speed said with no unit is in mm/s, the unit the robot's speeds are
# given in (60, 150); only right after a verb that sets the speed, and with nothing after it
# that makes it a length, a time, a floor ...
_SPEED_TO = ("(?:(?:加速|提速|减速|降速|加快|放慢|减慢|提高|降低|提升|速度调|速度调高|速度调低|调快|调慢|速度提|速度降|速度加|速度减|调速|降)"
             "(?:到|至)"
             # 速度设为八十, 把速度改成一百, 设置速度为六十: the speed set to a number
             "|速度(?:设置|设定|设|改|变|调整|定)(?:为|成|到|至)|(?:设置|设定|设|调整|改|调)速度(?:为|成|到|至))")
_NOT_UNIT = (f"(?![0-9.点零〇一二两三四五六七八九十百千万]|\\s*(?:{_LEN_RE}|{_TIME_RE}|度|°|步|楼|层|圈|号|倍|%|"
             "分之|多|来|几|每|/))")

_PATTERNS: list[tuple[str, re.Pattern]] = [
    ("speed_bare", re.compile(f"{_SPEED_TO}(?P<n>{MEASURE}){_NOT_UNIT}")),
    ("speed_per_first", re.compile(f"(?:{_PER_S})(?P<n>{MEASURE})(?P<u>{_SPEED_LEN})")),
    ("speed_unit_first", re.compile(f"(?P<n>{MEASURE})(?P<u>{_SPEED_LEN})(?:{_PER_S})")),
    ("floor", re.compile(f"(?P<n>{NUM})(?P<u>楼|层)(?!梯|道|房|顶)")),
    ("leg_no", re.compile(f"(?P<n>{NUM})(?:号)(?:腿|足|肢|脚)")),
    ("leg_ord", re.compile(f"第(?P<n>{NUM})(?:条|只|号)?(?:腿|足|肢|脚)")),
    ("turns", re.compile(f"(?P<n>{MEASURE}|一个)(?P<half>个半|半)?(?P<u>圈)(?P<half2>半)?")),
    ("angle", re.compile(f"(?P<n>{MEASURE})(?P<u>度|°)")),
    # 1分30秒, 两分钟三十秒, 一分零五秒: minutes and seconds, one time (it was the seconds alone)
    ("min_sec", re.compile(f"(?P<n>{MEASURE})(?:个)?(?:分钟|分)(?:零)?(?P<sec>{MEASURE})(?:秒钟|秒)")),
    ("minutes_half", re.compile(f"(?P<n>{MEASURE})(?:个)?分半(?:钟)?")),
    ("minutes_more", re.compile(f"(?P<n>{MEASURE})(?:个)?分多钟")),
    ("time", re.compile(f"(?P<n>{MEASURE})(?:个)?多?(?P<half>半)?(?P<u>{_TIME_RE})(?P<half2>半)?")),
    ("steps", re.compile(f"(?P<n>{MEASURE})(?:个)?(?P<u>步)(?!态)(?P<half>半)?")),
    ("length", re.compile(f"(?P<n>{MEASURE})(?:个)?(?P<u>{_LEN_RE})(?P<tail>半|多|[一二三四五六七八九](?![米步秒度分号])|[1-9](?![0-9.米步秒度分号楼层个次]))?")),
]
GAIT_RE = re.compile(r"(?P<g>[12345一二两三四五]\s*(?:\+|加|＋)\s*[12345一二两三四五])(?:的)?(?:步态|步行模式|步法|走法|步)?")
# legs swinging + legs standing, said either way round (四加二步态 is the 2+4 gait)
_GAIT_MAP = {"3+3": "3+3", "2+4": "2+4", "1+5": "1+5", "4+2": "2+4", "5+1": "1+5"}


def _gait(s: str) -> Optional[str]:
    s = s.replace(" ", "").replace("加", "+").replace("＋", "+")
    a, _, b = s.partition("+")
    av, bv = parse_number(a), parse_number(b)
    if av is None or bv is None:
        return None
    return _GAIT_MAP.get(f"{int(av)}+{int(bv)}")


def find_quantities(text: str) -> list[Quantity]:
    """All non-overlapping quantities in ``text``, leftmost-longest first."""
    found: list[Quantity] = []
    for kind, pat in _PATTERNS:
        for m in pat.finditer(text):
            q = _to_quantity(kind, m)
            if q is not None:
                found.append(q)
    for m in GAIT_RE.finditer(text):
        g = _gait(m.group("g"))
        if g:
            found.append(Quantity(m.start(), m.end(), "fb", g))
    found.sort(key=lambda q: (q.start, -(q.end - q.start)))
    out: list[Quantity] = []
    last = 0
    for q in found:
        if q.start >= last:
            out.append(q)
            last = q.end
    return out


def _to_quantity(kind: str, m: re.Match) -> Optional[Quantity]:
    n = m.group("n")
    v = 1.0 if n == "一个" else parse_number(n) if kind in ("floor", "leg_no", "leg_ord") else parse_measure(n)
    if v is None or v <= 0:
        return None
    s, e = m.start(), m.end()
    if kind == "speed_bare":        # the number only: the verb before it stays a word of its own
        return Quantity(m.start("n"), m.end("n"), "ve", {"mm_s": clean(v)})
    if kind == "floor":
        return Quantity(s, e, "dis_s", m.group(0)) if v == int(v) and v < 100 else None
    if kind.startswith("speed"):
        return Quantity(s, e, "ve", {"mm_s": clean(v * _LEN[m.group("u")] * 1000)})
    if kind.startswith("leg"):
        return Quantity(s, e, "use", f"leg_{int(v)}") if 1 <= v <= 6 and v == int(v) else None
    if kind == "turns":
        if m.group("half") or m.group("half2"):      # 一圈半, 两圈半 (it was two whole turns)
            v += 0.5
        return Quantity(s, e, "ang", clean(v * 360))
    if kind == "angle":
        return Quantity(s, e, "ang", clean(v))
    if kind == "min_sec":
        sec = parse_measure(m.group("sec"))
        return Quantity(s, e, "t", clean(v * 60 + sec)) if sec is not None and 0 <= sec < 60 else None
    if kind == "minutes_half":
        return Quantity(s, e, "t", clean((v + 0.5) * 60))
    if kind == "minutes_more":
        return Quantity(s, e, "t", clean(v * 60))     # 一分多钟: a minute and more, read as one
    if kind == "time":
        if m.group("half") or m.group("half2"):
            v += 0.5
        return Quantity(s, e, "t", clean(v * _TIME[m.group("u")]))
    if kind == "steps":
        # steps are whole: 三步半 is read as its lower end, three (as a range is), 半步 as a little
        if v < 1:
            return Quantity(s, e, "dis", {"amount": "little"}) if v == 0.5 and not m.group("half") else None
        if v != int(v):
            return None
        return Quantity(s, e, "dis", {"steps": int(v)})
    if kind == "length":
        tail = m.group("tail")
        if tail == "半":
            v += 0.5
        elif tail == "多":
            pass                        # 三米多: three metres and a bit, read as three
        elif tail:
            v += (int(tail) if tail.isdigit() else _DIGITS[tail]) / 10.0   # 一米五, 1米5 = 1.5 m
        return Quantity(s, e, "dis", {"m": clean(v * _LEN[m.group("u")])})
    return None
