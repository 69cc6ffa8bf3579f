"""Orders on a condition: 如果发现爆炸物就剪断电线, 去a306检查有没有危险品如果有就把它放进防爆罐.

A Command has no place for a condition (spec/commands.md), and the robot cannot know what it
will see. So the utterance is cut in two: a check (look for the thing, after whatever leads
to it) that is sent at once, and what to do next, which the host sends only when the check's
look has found the thing (or, for 如果没有, has not). ``condition`` does the cutting; the host
keeps the rest until the robot reports the look.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Optional

from .preprocess import normalise

_IF = r"(?:如果|要是|假如|假若|倘若|若是|万一|一旦|若)"
_SEE = r"(?:发现|看到|看见|检测到|探测到|找到|有|存在)"
_THEN = r"(?:的话)?,?(?:就|则|那么|那就|便|那|,)"
# 如果(在a306)发现爆炸物就剪断电线, 如果前面有人就停下, 要是没有人的话就进去, 如果有就把它放进防爆罐
IF_SEEN = re.compile(r"^(?P<pre>.*?),?" + _IF + r"(?P<where>(?!没|未)[^,就则]{1,10}?)??(?P<neg>没有|没|未)?" + _SEE +
                     r"(?:了)?(?P<thing>[^,就则那便]{0,12}?)" + _THEN + r"(?P<then>[^,].*)$")
# 发现可疑包裹后剪断电线, 看到危险品以后就把它放进防爆罐
# (后退 after 就 is the order, not 后: 看见可疑人员就后退三米 looked for 可疑人员就)
WHEN_SEEN = re.compile(r"^(?P<pre>.*?),?(?:发现|看到|看见|检测到|找到|寻找)(?:了)?(?P<thing>[^,后就]{1,12}?)"
                       r"(?:以后|之后|(?<!然)后(?![退面方边])|的时候|时(?=,|立即|马上|立刻|就)),?"
                       r"(?:就|立即|马上|立刻)?(?P<then>[^,].*)$")
# 有危险品的话就拿起来
HAS_THEN = re.compile(r"^(?P<pre>.*?),?有(?P<thing>[^,]{1,12}?)的话,?(?:就)?(?P<then>[^,].*)$")
# 看到包裹就拿起来, 发现可疑人员立即报告, 没发现人就回来: no 如果, the 就 (立即…) says it
BARE_SEEN = re.compile(r"^(?P<pre>.*?),?(?P<neg>没有|没)?(?:发现|看到|看见|检测到|探测到|找到|寻找)(?:了)?"
                       r"(?P<thing>[^,就则那便]{1,12}?)(?:的话)?,?(?:就|则|便|(?=立即|马上|立刻))(?P<then>[^,].*)$")

# 去a306看看有没有人,没有就回来, 检查有没有包裹,有的话就拿起来: the answer to the look's question, no 如果
# (有人就停下: the thing said again)
ANSWERED = re.compile(r"^(?P<pre>.*?有没有[^,]{1,12}?),(?:(?P<neg>没有|没)|有)(?P<again>[^,就则]{0,12}?)(?:的话)?,?"
                      r"(?:就|则|那就|那么)(?P<then>[^,].*)$")

# 如果有人就停下,否则继续前进; …,没有就回来: what to do when the look finds the opposite
OTHERWISE = re.compile(r",?(?:否则|不然|要不然|要不|反之)(?:的话)?,?(?:就|则|那就|那么)?(?=[^,])"
                       r"|,?(?:如果|要是)?(?<!有)没有(?:的话)?,?(?:就|则|那就|那么)(?=[^,])"
                       # …,没有人就继续前进, …,如果没发现的话就回来: the thing said again, or nothing
                       r"|(?:,(?:如果|要是|假如)?|如果|要是|假如)(?:没有|没)(?:发现|看到|看见|找到)?(?:了)?"
                       r"(?P<again>[^,就则]{0,12}?)(?:的话)?,?(?:就|则|那就|那么)(?=[^,])")
# 发现可疑包裹后立即报告: what the look shows is the report; nothing more to send
_REPORT = re.compile(r"^(?:立即|马上|立刻)?(?:报告|汇报|通知我|告诉我|提醒我|报警)(?:一下)?$")
# 回来, 返回, 撤回来 said alone after the look (…,没有就回来)
_COME_BACK = re.compile(r"^(?:马上|立即|立刻|就)?(?:走|退|撤)?(?:回来|回去|返回)(?:吧)?$")
# 绕过去, 绕开它 said of the thing the look saw
_AROUND_IT = re.compile(r"^(?:马上|立即|立刻)?(?:绕过去|绕开|绕过|绕过它|绕开它)(?=$|,|然后|再)")
# the verbs whose action is about a thing: 有危险品的话就拿起来 picks up the 危险品
_ON_A_THING = ("PickUp", "Take", "Cut", "Clamp", "TakeOut")


@dataclass(frozen=True)
class Condition:
    """``check``: the words to send now (ends looking for ``thing``); ``then``: the words to send
    once the look has found it (``absent``: once it has not); empty when the look is all;
    ``otherwise``: the words to send when the look finds the opposite (否则…), else empty."""

    check: str
    thing: str
    then: str
    absent: bool = False
    otherwise: str = ""         # 否则…: the words to send when the look finds the opposite

    def to_json(self) -> dict:
        """As the host, the fusion CLI and the console show it (what waits on the look)."""
        return {"thing": self.thing, "then": self.then, "absent": self.absent, "otherwise": self.otherwise}

    def consequence(self) -> str:
        """``then`` as it is to be understood: the thing written in for 它, or where an action about
        a thing names none (拿起来 → 把危险品拿起来)."""
        from .anaphora import PRONOUN
        from .pipeline import parse

        if not self.then or self.absent:
            return self.then
        if _AROUND_IT.match(self.then):     # 看到防爆罐就绕过去: past the thing seen
            return _AROUND_IT.sub("绕过" + self.thing, self.then)
        if PRONOUN.search(self.then):
            return PRONOUN.sub(self.thing, self.then)
        for said in (self.then, "把" + self.thing + self.then, self.then + self.thing):
            if not any(a.verb in _ON_A_THING and a.object is None for a in parse(said).actions):
                return said
        return self.then


def condition(text: str) -> Optional[Condition]:
    """The condition ``text`` says its order hangs on, or None for an order without one."""
    t = normalise(text or "").replace(" ", "")
    m = IF_SEEN.match(t)
    if m is None:
        m = WHEN_SEEN.match(t) or HAS_THEN.match(t) or BARE_SEEN.match(t) or ANSWERED.match(t)
    if m is None:
        return None
    parts = m.groupdict()
    pre = (parts.get("pre") or "").strip(",")
    pre = re.sub(r"(?:然后|再|接着)$", "", pre)
    pre = re.sub(_IF + "$", "", pre).strip(",")       # 一旦发现爆炸物立即停止: no 就, the 一旦 left before it
    thing = (parts.get("thing") or "").strip()
    then = parts["then"].strip(",")
    where = re.sub(r"^(?:你|您|机器人)", "", parts.get("where") or "")      # 如果你看到了…: the robot
    if not thing:
        thing = _looked_for(pre)        # 去a306检查有没有危险品,如果有就…: the thing the check looks for
        if not thing or (parts.get("again") or thing) != thing:
            return None                 # (…有没有人，有车就停下: another thing than the look's)
    if len(thing) > 1 and thing[0] == "有" and thing[1] not in "害毒机效用关名趣利线":
        thing = thing[1:]               # 要是看到有人，马上停下: 人 (it looked for a thing named 有人); 有害气体 stays
    if thing in ("什么", "什么东西", "任何东西"):     # 要是没发现什么就回来: any thing at all
        thing = "东西"
    lead = (pre + ",") if pre else ""
    looks = bool(pre) and _looked_for(pre) == thing
    # the look is 看看有没有X: a look for X from where the robot is (寻找人 looked for a place 人)
    if where[:1] in ("在", "到"):       # 如果在a306发现危险品: go there, then look
        check = lead + "去" + where[1:] + ",看看有没有" + thing
    elif where:                         # 如果前面有人, 如果那边有人 (a pointing says where)
        check = lead + where + "有没有" + thing
    else:
        check = pre if looks else lead + "看看有没有" + thing
    otherwise = ""
    o = OTHERWISE.search(then) if not parts.get("neg") else None
    if o is not None and (o.group("again") or thing) not in (thing, "东西", "什么"):
        o = None            # …,没有爆炸物就前进: on another thing, which this look does not look for
    if o is not None and o.start() > 0:
        then, otherwise = then[:o.start()].strip(","), then[o.end():].strip(",")
    if _REPORT.match(then):
        then = ""
    # (a room said bare, 如果a302没有人，就进去看看, is the room too)
    inside = re.fullmatch(r"(?:在|到)?(.+?)(?:里面|里|内|中)", where) or re.fullmatch(r"(?:在|到)?([a-z]\d{3})", where)
    if _COME_BACK.match(then) or _COME_BACK.match(otherwise):
        from .frames import goes_somewhere
        from .pipeline import parse

        if any(goes_somewhere(a) for a in parse(check).actions):
            # 去a306看看有没有人，没有就回来: back to where the check set out (the host's 刚才的位置), not a step
            then, otherwise = _COME_BACK.sub("回到刚才的位置", then), _COME_BACK.sub("回到刚才的位置", otherwise)
    if inside:      # 如果a302里面没有人就进去检查 (有人就停下，否则进去检查): into a302
        into = r"^(?:走进去|进去|进入(?=$|,|然后|再|检查|看|查|观察|拿|找))"
        then, otherwise = re.sub(into, "进入" + inside.group(1), then), re.sub(into, "进入" + inside.group(1), otherwise)
    return Condition(check=check, thing=thing, then=then, absent=bool(parts.get("neg")), otherwise=otherwise)


def _looked_for(text: str) -> Optional[str]:
    """The thing the last look of ``text`` looks for (检查有没有危险品 → 危险品), else None."""
    if not text:
        return None
    from .pipeline import parse

    for a in reversed(parse(text).actions):
        if a.verb == "Observe" and a.object is not None:
            return a.object.name
    return None
