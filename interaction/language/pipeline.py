"""The ``Language`` pipeline: named stages over one ``Utterance`` (spaCy-style).

    preprocess → classes (layer-1 CRF over the lexicon floor) → chunks (layer-2 CRF)
    → clauses (layer-3 CRF) → relate (SVM inside the frame stage) → frame → Command

Each learned stage loads its model file from ``models/``; with a model file
missing (or ``use_crf=False``) a stage runs its rule floor alone, which the
ablation benchmark and the first-load path both use.
"""
from __future__ import annotations

import logging
import re
import threading
import unicodedata
from pathlib import Path
from typing import Callable, NamedTuple, Optional

from interaction.command import Command

from .chunks import group_chunks, make_clauses, rule_chunk_labels, rule_clauses
from .classes import lexicon_spans, pos_nouns
from .frames import FrameBuilder
from .lexicon import Lexicon, default_lexicon
from .numbers import GAIT_RE
from .preprocess import (GUARD_STOP, HAN, PATROL_CORRIDOR, REPEAT_ALL, REPEAT_CLAUSE, REPEAT_MAX, Preprocessor,
                         normalise, repeat_count)
from .relations import RelationModel
from .utterance import Utterance

MODELS_DIR = Path(__file__).resolve().parent / "models"
# Utterances are short; longer input is not one spoken instruction (and must answer fast).
MAX_CHARS = 200
log = logging.getLogger(__name__)


class ParseError(ValueError):
    """Raised by ``Language.parse_strict`` when the text holds no robot instruction."""


class Language:
    """The instruction-understanding pipeline; ``__call__(text) -> Utterance``."""

    def __init__(self, lexicon: Optional[Lexicon] = None, models_dir: Path = MODELS_DIR,
                 layers: tuple[str, ...] = ("l1", "l2", "l3", "svm")):
        self.lexicon = lexicon or default_lexicon()
        self.models_dir = Path(models_dir)
        self.layers = layers
        self.preprocess = Preprocessor(self.lexicon)
        self.tagger = None
        if any(x in layers for x in ("l1", "l2", "l3")) and \
                any(self.models_dir.glob("*.crfsuite")):
            from .crf import CascadedTagger
            self.tagger = CascadedTagger.load(self.models_dir, self.lexicon, layers)
        relate = RelationModel.load(self.models_dir / "relation_svm.joblib") if "svm" in layers \
            else RelationModel()
        self.frame = FrameBuilder(self.lexicon, relate)
        self.pipeline: list[tuple[str, Callable[[Utterance], Utterance]]] = [
            ("preprocess", self.preprocess), ("classes", self.tag_classes),
            ("chunks", self.tag_chunks), ("clauses", self.tag_clauses), ("frame", self.frame)]

    @property
    def pipe_names(self) -> list[str]:
        return [n for n, _ in self.pipeline]

    def tag_classes(self, utt: Utterance) -> Utterance:
        spans = lexicon_spans(utt, self.lexicon)
        if self.tagger is not None and self.tagger.has("l1"):
            spans = self.tagger.classes(utt, spans)
        else:
            spans = pos_nouns(utt, spans, self.lexicon)
        utt.spans = spans
        return utt

    def tag_chunks(self, utt: Utterance) -> Utterance:
        labels = rule_chunk_labels(utt.spans)
        starts = None
        if self.tagger is not None and self.tagger.has("l2"):
            labels, starts = self.tagger.chunks(utt, labels)
        utt.chunks = group_chunks(utt.spans, labels, starts)
        return utt

    def tag_clauses(self, utt: Utterance) -> Utterance:
        starts = rule_clauses(utt.chunks)
        if self.tagger is not None and self.tagger.has("l3"):
            starts = self.tagger.clauses(utt, starts)
        utt.clauses = make_clauses(utt.chunks, starts)
        return utt

    def __call__(self, text: str) -> Utterance:
        utt = Utterance(text=text if isinstance(text, str) else str(text))
        if not utt.text.strip() or not normalise(utt.text):
            utt.command = Command(text=utt.text, error="empty")
            return utt
        if len(utt.text) > MAX_CHARS or mode_switch(utt.text, self.lexicon) or \
                not HAN.search(utt.text) and not GAIT_RE.fullmatch(utt.text.strip()):    # 2+4: a gait
            utt.command = Command(text=utt.text, error="no_action")
            return utt
        for _, stage in self.pipeline:
            utt = stage(utt)
        return utt

    def parse(self, text: str) -> Command:
        """The Command for ``text``; never raises (bad input gives ``error`` set)."""
        try:
            return self(text).command
        except (ValueError, KeyError, IndexError, TypeError, AttributeError):
            # A pipeline bug on odd input must not take the caller down; the text holds no action we can trust.
            log.exception("language pipeline failed on %r", text)
            return Command(text=text if isinstance(text, str) else str(text), error="no_action")

    def parse_strict(self, text: str) -> Command:
        """Like ``parse`` but raises ``ParseError`` when ``error`` is set."""
        cmd = self(text).command
        if cmd.error:
            raise ParseError(f"{cmd.error}: {text!r}")
        return cmd


_default: Optional[Language] = None
_lock = threading.Lock()


def default_language() -> Language:
    """The shared pipeline with the shipped models, built once (thread-safe)."""
    global _default
    if _default is None:
        with _lock:
            if _default is None:
                lang = Language()
                lang("向前走")    # warms jieba and the CRF taggers
                _default = lang
    return _default


def parse(text: str) -> Command:
    """Chinese instruction → Command (shared/spec/commands.md). Loads models lazily, once."""
    return default_language().parse(text)


_MODE_RE_CACHE: dict[int, re.Pattern] = {}


def mode_switch(text: str, lexicon: Optional[Lexicon] = None) -> Optional[str]:
    """``"posture"|"speech"|"combined"`` when ``text`` asks to switch interaction mode, else None."""
    lex = lexicon or default_lexicon()
    key = id(lex)
    if key not in _MODE_RE_CACHE:
        phrases = sorted(((p, m) for m, ps in lex.mode_phrases.items() for p in ps),
                         key=lambda x: -len(x[0]))
        verbs = sorted(lex.mode_verbs, key=len, reverse=True)
        alt = "|".join(re.escape(p) for p, _ in phrases)
        _MODE_RE_CACHE[key] = re.compile(
            f"^(?:{'|'.join(re.escape(v) for v in verbs)})?(?P<p>{alt})(?:吧|了|啊)?$")
        _MODE_RE_CACHE[-key] = dict(phrases)     # type: ignore[assignment]
    t = normalise(text)
    for w in sorted(lex.stop_words, key=len, reverse=True):
        if t.startswith(w):
            t = t[len(w):]
    t = t.replace(",", "")
    m = _MODE_RE_CACHE[key].match(t)
    if not m:
        return None
    return _MODE_RE_CACHE[-key][m.group("p")]     # type: ignore[index]


# 去a306怎么走, a306在哪里, 到电梯怎么去, 查询去a306的路线, 从这里到a306的路径: the operator asks the
# way (the paper's speech mode "queries the path"); the host shows the route and sends nothing.
_ASK_WAY = re.compile(
    r"^(?:请问|请|帮我|麻烦)?(?:查询|查一下|查找|规划|显示|告诉我|看看)?(?:一下)?"
    r"(?:从(?:这里|这儿|这边|当前位置|现在的位置)|从此处)?"
    r"(?:去|到|前往|走到|去往|回到|返回|离)?(?P<place>[^,，。？?！!\s]{1,20}?)"
    r"(?:还)?(?:要|需要|得)?"
    r"(?:怎么走|怎么去|怎样走|怎样去|如何走|如何去|要怎么走|该怎么走|的路线|的路径|的路|路线|路径|"
    r"在哪里|在哪儿|在哪|在什么地方|在什么位置|有多远|多远|多久|多长时间|几分钟|在几楼|在哪层|在哪一层|"
    r"在哪个房间|在哪间屋子?|在哪个屋子?|"
    # 去a306的路通吗, 到电梯走得通吗: whether the way there is open (the route, or why there is none)
    r"的路(?:还)?(?:通吗|通不通|通了吗|通没通|能走吗|能不能走|好走吗)|(?:的路)?(?:还)?(?:走得通|能走通|走不走得通|"
    r"能不能走通|通不通|过得去|能过去|能不能过去))"
    r"(?:呢|啊|呀|吗|不)?[?？]?$")
# 去a306的路通吗, 走得通吗: a route question that asks whether the way is open
PASSABLE_ASKED = re.compile(r"(?:的路(?:还)?(?:通吗|通不通|通了吗|通没通|能走吗|能不能走|好走吗)|走得通|能走通|走不走得通|"
                            r"能不能走通|通不通|过得去|能过去|能不能过去)(?:呢|啊|呀|吗|不)?[?？]?$")
# 哪里有危险品, 哪个房间有爆炸物: where such a thing is, answered as the way to the nearest one
_ASK_WHERE_THING = re.compile(
    r"^(?:请问|请|帮我|麻烦)?(?:告诉我|查一下|看看)?(?:一下)?(?:哪里|哪儿|什么地方|哪个房间|哪间屋子?|哪个屋子?|哪层楼?)"
    r"(?:还)?有(?P<place>[^,，。？?！!\s]{1,20}?)(?:呢|啊|呀|吗)?[?？]?$")
_NOT_A_PLACE = {"这里", "那里", "这儿", "那儿", "这边", "那边", "我", "你", "我们", "机器人", "现在",
                "前面", "后面", "前方", "后方", "左边", "右边", "这条路", "那条路", "路"}


# 你在哪里, 报告位置, 你现在的位置: where the robot is, answered from its telemetry (ASR writes
# 哪里 as 那里 too: 你在那里)
_ASK_WHERE = re.compile(
    r"^(?:请问|请|麻烦)?(?:(?:你|机器人)(?:现在|目前|当前)?(?:在哪里|在哪儿|在哪|在那里|在那儿|在什么地方|在什么位置|的位置(?:在哪里|在哪)?)"
    r"|(?:报告|汇报|告诉我|说一下|说说|显示)(?:一下)?(?:你的|机器人的)?(?:现在的?|当前的?|目前的?)?(?:位置|方位)"
    r"|(?:你的|机器人的)?(?:现在的?|当前的?|目前的?)(?:位置|方位)(?:在哪里|在哪|是哪里)?"
    r"|(?:你|机器人)(?:现在|目前|当前)?在(?:几楼|几层|哪层|哪一层|哪个楼层|哪个房间|什么房间)"
    # 这是哪里, 这里是哪个房间: where the robot stands
    r"|(?:这里|这儿|这)(?:是)?(?:哪里|哪儿|什么地方|哪个房间|什么房间|几楼|哪一层)"
    # 现在在哪, 在哪里 (said to the robot), 你到哪了, 走到哪里了: how far it has got
    r"|(?:现在|目前|当前)?在(?:哪里|哪儿|哪)"
    r"|(?:你|机器人)?(?:现在|目前|当前)?(?:到|走到)(?:哪里|哪儿|哪)了?"
    # 现在朝哪个方向, 你面朝哪边, 头朝哪: its heading (the answer has it after the place)
    r"|(?:你|机器人)?(?:现在|目前|当前)?(?:的)?(?:头)?(?:朝|面朝|面向|朝着|对着|冲着)(?:的是)?"
    r"(?:哪个方向|哪边|哪里|哪儿|哪|什么方向|哪个方位|哪一边)"
    r"|(?:你|机器人)?(?:现在|目前|当前)?(?:的)?(?:朝向|方向|航向|方位)(?:是)?(?:哪边|哪里|什么|多少|哪个方向))"
    r"(?:呢|啊|呀|吗)?[?？]?$")


_PART = "(?:夹钳|夹子|钳子|夹爪|剪刀|剪子|窥镜|内窥镜|左臂|右臂|左手|右手|双臂|两臂|左肢|右肢|机身|身体)"
# 报告状态, 你现在什么状态, 现在速度是多少, 什么步态, 你拿着什么: the robot's state, answered from its
# telemetry as 你在哪里 is (where it is, then its gait, speed, limbs, tools, body and balance)
_ASK_STATUS = re.compile(
    r"^(?:请问|请|麻烦)?(?:你|机器人)?(?:现在|目前|当前)?"
    r"(?:(?:报告|汇报|告诉我|说一下|说说|显示)(?:一下)?(?:你的|机器人的|自己的)?(?:现在的?|当前的?|目前的?)?"
    r"(?:状态|状况|工作状态|运行状态|速度|步态)"
    r"|(?:你的|机器人的)?(?:现在的?|当前的?|目前的?)?(?:状态|状况|速度|步态)(?:是|有)?(?:多少|多快|什么|啥|怎么样|如何|正常吗|好吗)"
    r"|(?:是|用的是|用的|用|在用)?(?:什么|啥|哪种|哪个)(?:状态|步态|速度)"
    r"|(?:手里|手上)?(?:拿着|夹着|抓着|拿了|夹了|抓了)(?:什么|啥)(?:东西)?"
    r"|(?:手里|手上|夹钳里|夹钳上|夹子里|钳子里)(?:有没有|有|拿着|夹着|抓着)(?:东西|什么东西)(?:吗|没有)?"
    r"|(?:有没有|有)(?:拿着|夹着|抓着)(?:东西|什么东西)(?:吗|没有)?"
    r"|(?:状态|状况)(?:怎么样|如何|正常吗|好吗)"
    # 还有多少电, 电量多少: the battery, when the robot reports one (the simulated one does not)
    r"|(?:还有|还剩)(?:多少|几格)(?:电|电量)|(?:电量|电池|电池电量)(?:还有|还剩)?(?:多少|怎么样|够吗|够不够)"
    # 你在干什么, 还要多久, 任务进度怎么样: what it is doing and how long is left (the host adds it)
    r"|(?:在|正在)(?:干什么|干嘛|做什么|干啥|做啥|忙什么)"
    r"|(?:还要|还需要|还得)(?:多久|多长时间|几分钟|多少时间)(?:才能?)?(?:到|完成|做完|好|结束)?(?:了)?"
    r"|(?:任务|指令|工作)?(?:进度|进展)(?:怎么样|如何|多少|到哪了)?"
    r"|(?:有没有|有)(?:故障|问题|异常|报警)(?:吗|没有)?|(?:一切)?(?:正常吗|还好吗|好吗)"
    # 夹钳是开着的吗, 左臂抬起来了吗, 窥镜是什么状态: a tool or limb (the state answer says each)
    rf"|{_PART}(?:现在|目前)?(?:是)?(?:开着|关着|张开|张着|合上|合着|闭合|打开|关闭|伸出|收回|抬起|放下|抬着|放着|伸着|收着"
    r"|开|关)(?:的|了|来了|去了|起来了|下来了|下了|起了)?(?:吗|没有|没)"
    rf"|{_PART}(?:现在|目前)?(?:是)?(?:开着还是关着|开的还是关的|开还是关|什么状态|啥状态|怎么样|的状态)"
    # 任务完成了吗, 到了吗, 走了多远: how far the command under way has got
    r"|(?:任务|指令|动作)?(?:完成|做完|执行完|结束)了(?:吗|没有|没)|(?:到了|到达了|到位了)(?:吗|没有|没)"
    r"|(?:已经)?走了(?:多远|多少米|多少距离|多长)(?:了)?)"
    r"(?:呢|啊|呀|吗)?[?？]?$")


# 前面的路通吗, 前方有障碍吗, 这条路走得通吗: how far the way ahead is free, answered from the map
_ASK_AHEAD = re.compile(
    r"^(?:请问)?(?:(?:你|机器人)?(?:的)?(?:正前方|前面|前方|往前)(?:的路)?|这条路|路)(?:还)?"
    r"(?:通吗|通不通|通了吗|通没通|能走吗|能不能走|好走吗|走得通吗|能走通吗|过得去吗|能过去吗|"
    r"有障碍物?吗|有没有障碍物?|有东西挡着吗|有没有东西挡着|有路吗|有没有路)"
    r"(?:呢|啊|呀|吗)?[?？]?$")


# 地图上有哪些障碍, 哪里有障碍, 障碍在哪里, 记录了几处障碍, 哪些路不通: the blockages robots met,
# answered from the map (it was no instruction)
_BLOCK = r"(?:障碍物|障碍|路障|堵塞|阻挡)"
_ASK_BLOCKAGES = re.compile(
    r"^(?:请问)?(?:现在)?(?:地图上|地图里|图上|路上|楼里|这层楼?|这一层)?(?:还)?(?:都)?"
    rf"(?:(?:有|记录了|记了|标了|标记了)(?:哪些|什么|几处|几个|多少处?|多少个)(?:的)?{_BLOCK}(?:记录)?"
    rf"|(?:哪里|哪儿|哪些地方|什么地方)(?:还)?(?:有|记录了|标了)?{_BLOCK}"
    rf"|{_BLOCK}(?:记录)?(?:都)?(?:在)?(?:哪里|哪儿|哪些地方|什么地方|在哪)|(?:列出|显示|报告|说说|说一下)(?:一下)?(?:所有的?)?{_BLOCK}(?:记录|列表)?"
    r"|(?:哪些|哪条|哪几条)(?:路)?(?:不通|走不通|被堵了|堵了))"
    r"(?:呢|啊|呀|吗)?[?？]?$")


def blockages_query(text: str) -> bool:
    """True when ``text`` asks where the map's blockages are (地图上有哪些障碍, 哪些路不通)."""
    # as said too: 有多少处障碍 is rewritten as a look (看看有没有障碍)
    return any(_ASK_BLOCKAGES.match(t.replace(" ", "").replace(",", "").replace("，", ""))
               for t in (normalise(text), unicodedata.normalize("NFKC", text or "").strip()))


def ahead_query(text: str) -> bool:
    """True when ``text`` asks whether the way ahead is open (前面的路通吗, 前方有障碍吗, 路通了吗)."""
    return bool(_ASK_AHEAD.match(normalise(text).replace(" ", "").replace(",", "")))


def status_query(text: str) -> bool:
    """True when ``text`` asks how the robot is (报告状态, 现在速度是多少, 你拿着什么)."""
    # as said too: the rewrites that read 任务完成 as done (then…) leave 任务完成了吗 no question
    return any(_ASK_STATUS.match(t.replace(" ", "").replace(",", "").replace("，", ""))
               for t in (normalise(text), unicodedata.normalize("NFKC", text or "").strip()))


def where_query(text: str) -> bool:
    """True when ``text`` asks where the robot is (你在哪里, 报告位置, 机器人现在在什么位置)."""
    return bool(_ASK_WHERE.match(normalise(text).replace(" ", "").replace(",", "")))


# 路通了, 障碍物搬走了, 清除障碍记录: the operator says what blocked the way is gone (a statement to the
# host, which clears the blockages robots met there: hexweb.blockages); a302门口的路通了 those at a
# place; 清除所有障碍记录 all of them. The completed form only: 把障碍物搬走 is an order to the robot,
# which it cannot carry out.
_GONE = "(?:清除|清理|清走|清掉|移走|移开|移除|搬走|搬开|搬掉|挪开|挪走|拿走|推开|排除|清)(?:干净|好|完|掉|完毕)?"
_BLOCKER = "(?:障碍物?|路障|杂物|废墟|瓦砾|碎石|石头|倒塌物|堵塞物|挡路的东西|路上的东西|那些东西|那个东西|东西)"
_WAY = "(?:路|道路|通道|过道|楼道|这条路|那条路)"
_HERE = "(?:那边|这边|前面|这里|那里|这儿|那儿|附近|眼前)"
_AT = "(?:里面|里|上|边|旁边|附近|那边|这边|前面|外面)"
_NOT_AT = {"路上", "地上", "路面", "路中间", "地面", "刚才", "现在"}
_CLEARED_ALL = re.compile(
    r"^(?:(?:清除|清空|删除|去掉)(?:所有|全部|一切)(?:的)?(?:障碍物?|路障)(?:的)?(?:记录|纪录)?"
    rf"|(?:所有|全部)(?:的)?{_BLOCKER}(?:都|全)?(?:已经|已)?(?:被)?(?:{_GONE}了|{_GONE}|没有了|没了)"
    r"|(?:所有的?)?路都(?:已经)?(?:通了|畅通了|能走了|可以走了))"
    r"(?:吧|啊|呀|啦)?$")
_CLEARED = re.compile(
    rf"^(?:报告)?(?:{_HERE}(?:的)?|(?P<place>[a-z0-9\u4e00-\u9fff]{{1,12}}?)(?P<at>{_AT})?的)?(?:"
    rf"{_WAY}(?:已经|现在|又|已)*(?:通了|畅通了|可以走了|能走了|可以通过了|能通过了|打通了|{_GONE}了)"
    r"|(?:已经|现在|又|已)*(?:通了|畅通了|打通了)"        # 通了 said alone; 可以走了 alone is "go on""
    rf"|{_BLOCKER}(?:都|全)?(?:已经|已|现在)?(?:被)?(?:人)?(?:{_GONE}了|没有了|没了|不在了|不见了)"
    rf"|(?:障碍物?|路障)(?:已经|已)(?:被)?{_GONE}"
    r"|(?:现在)?(?:已经)?没有(?:障碍物?|路障|东西挡着?)了"
    r"|(?:清除|删除|去掉)(?:这个|那个)?(?:障碍物?|路障)(?:的)?(?:记录|纪录))"
    r"(?:吧|啊|呀|啦)?$")


class Cleared(NamedTuple):
    """What ``cleared_statement`` heard: ``scope`` "near" (where the robot is), "place" (at
    ``place``, as said) or "all"."""
    scope: str
    place: Optional[str] = None


def cleared_statement(text: str) -> Optional[Cleared]:
    """What ``text`` says is clear again: 路通了, 障碍物搬走了, 清除障碍记录 near the robot;
    a302门口的路通了 at a place; 清除所有障碍记录 everywhere; else None. The host clears the
    blockages robots found there (hexweb.blockages) and sends the robot nothing; the order
    把障碍物搬走 is none."""
    t = re.sub(r"[\s,，。.!！~～]+", "", normalise(text or ""))
    if not t:
        return None
    if _CLEARED_ALL.match(t):
        return Cleared("all")
    m = _CLEARED.match(t)
    if m is None:
        return None
    place = m.group("place")
    if place and not {place, place + (m.group("at") or "")} & (_NOT_AT | _NOT_A_PLACE):
        return Cleared("place", place)
    return Cleared("near")


def guard_only(text: str) -> bool:
    """True when ``text`` is only a rule for walks to come (遇到障碍就停下, 碰到墙就停): no walk of its
    own, which it walked to a thing named 障碍 (after a walk it is part of that walk: preprocess)."""
    t = normalise(text).replace(" ", "").strip(",")
    m = GUARD_STOP.search(t)
    return m is not None and m.start() == 0


# the lexicon classes of words a beyond word may sit inside without counting (灭火器, 门口, 跳舞机…)
_KNOWN_WORDS = ("obj", "dis_s", "dis_g", "v1", "v2", "use")
# 打开包裹, 把箱子打开: opening a thing (not a tool, 打开夹钳), which the robot cannot; Loosen would
# open its clamp, and let go of the thing when it held it
_OPEN_WORDS = ("打开", "开启")      # the lexicon's opening verbs; 剪开红线 is a Cut
_BETWEEN = ("dem", "o", "ve", "stop")     # 打开那个箱子, 打开一下包裹


def _opens_a_thing(lex, t: str) -> Optional[str]:
    """打开包裹 (the first such opening said), else None."""
    ms = lex.match(t)
    for k, m in enumerate(ms):
        if t[m.start:m.end] not in _OPEN_WORDS or m.cls not in ("v1", "v2"):
            continue
        after = next((n for n in ms[k + 1:] if n.cls not in _BETWEEN), None)
        if after is not None and after.cls == "obj":
            return t[m.start:m.end] + t[after.start:after.end]
        before = ms[k - 1] if k else None
        ba = ms[k - 2] if k > 1 else None
        if before is not None and before.cls == "obj" and ba is not None and ba.cls == "pre" and \
                t[ba.start:ba.end] == "把":
            return t[m.start:m.end] + t[before.start:before.end]
    return None


# 左转-30度, 向前走负五米, 向前走0米: a measure of zero or less (the sign was dropped: it turned the
# default 90°, walked 5 m, or walked to a thing named 0米); 3-5米 is a range, 一百零五米 105 m
_UNIT = r"(?:米|厘米|公分|毫米|度|秒|分钟|步|圈|毫米每秒|mm/s)"
_CN_DIGITS = "零一二两三四五六七八九十百千万点"
NONPOSITIVE = re.compile(rf"(?<![\d./{_CN_DIGITS}])(?:(?:[-−]|负)\s*(?:\d+(?:\.\d+)?|[{_CN_DIGITS}]+)"
                         rf"|0+(?:\.0+)?|零(?:点零+)?)\s*{_UNIT}"
                         rf"|(?<=[到为成至])(?:[-−]|负)\s*(?:\d+(?:\.\d+)?|[{_CN_DIGITS}]+)")     # 加速到-50


def nonpositive_measure(text: str) -> Optional[str]:
    """The first distance, angle, time or speed of zero or less in ``text`` (左转-30度 → "-30度"),
    else None. The Command has no room for one (spec: every measure is > 0), and dropping its sign
    or the whole measure changes the order, so the host refuses it whole."""
    m = NONPOSITIVE.search(normalise(text or "").replace(" ", ""))
    return m.group(0) if m else None


def repeats_out_of_range(text: str) -> Optional[str]:
    """The first count of times in ``text`` that is not 1 to ``REPEAT_MAX`` (左转二十次 → "二十次",
    巡逻走廊零次), else None. Such a count is left unread by the preprocessing (a thing named 二十次),
    so the host refuses the whole order with it rather than do it once or ten times."""
    t = normalise(text or "").replace(" ", "")
    for rx, groups in ((PATROL_CORRIDOR, ("n1", "n2")), (REPEAT_ALL, ("n",)), (REPEAT_CLAUSE, ("n",))):
        for m in rx.finditer(t):
            for g in groups:
                if m.group(g):
                    n = repeat_count(m.group(g))
                    if n is None or not 1 <= n <= REPEAT_MAX:
                        return t[m.start(g):m.end()]
    return None


def beyond_repertoire(text: str) -> Optional[str]:
    """The first thing ``text`` asks that the robot cannot do (lexicon ``beyond``: 灭火, 推开, 开门),
    else None. One inside a longer word the lexicon knows, or across the edge of one, does not
    count: 拿起灭火器, 去门口 and 离开火焰 are commands. The host refuses the whole command with it rather than do the rest."""
    lex = default_lexicon()
    t = normalise(text or "").replace(" ", "").replace("都", "")    # 把门都关上 says 门关上
    if not t:
        return None
    if not lex.beyond:
        return _opens_a_thing(lex, t)
    known = [(m.start, m.end) for m in lex.match(t) if m.cls in _KNOWN_WORDS]
    found: list[tuple[int, str]] = []
    for w in lex.beyond:
        start = t.find(w)
        while start >= 0:
            end = start + len(w)
            inside = any(a <= start and end <= b and (b - a) > len(w) for a, b in known)       # 灭火器
            # begun inside one known word and ended inside the next: 离开|火焰 holds no 开火 (打开门 has 开门)
            across = any(a < start < b for a, b in known) and any(a < end < b for a, b in known)
            if not inside and not across:
                found.append((start, w))
                break
            start = t.find(w, start + 1)
    return min(found, key=lambda f: (f[0], -len(f[1])))[1] if found else _opens_a_thing(lex, t)


def route_query(text: str) -> Optional[str]:
    """The place named when ``text`` asks the way there (去a306怎么走 -> "a306"), else None.

    The place is as said; ``parse("去" + place)`` is the Command whose route answers it. Asking
    where the robot is (你在哪里) or about a pronoun (那边怎么走) is no route question."""
    t = normalise(text).replace(" ", "")
    m = _ASK_WAY.match(t) or _ASK_WHERE_THING.match(t)
    if not m:
        return None
    place = m.group("place")
    if place in _NOT_A_PLACE or re.search("然后|接着|之后|再", place) or \
            not (HAN.search(place) or re.search(r"[a-z]\d", place)):
        return None
    return place
