"""Stage 4: verb frames → Actions, then the Command (spec rules 1–9).

Each clause's verb picks a frame: which chunks fill which slots, which
relation a place takes, and which slots are essential. Ellipsis (rule 5),
deixis and ``needs`` (rule 9) are decided over the whole instruction.
"""
from __future__ import annotations

import copy
import dataclasses
import json
import re
from pathlib import Path
from typing import Optional

from interaction.command import (LIMB_VERBS, OBJECT_ELLIPSIS_VERBS, Action, Command, Deixis,
                                 Entity, Place)

from .lexicon import Lexicon
from .relations import RelationModel, arrange
from .utterance import Chunk, Clause, Span, Utterance

NOUNS = ("obj", "dis_s", "dis_g")
FRAMES_PATH = Path(__file__).resolve().parent / "data" / "frames.json"
_PLACE_DEMS = ("那里", "这里", "那边", "这边", "那儿", "这儿", "那边儿", "这边儿", "那头", "这头", "那处", "此处")
_XIA_IS_ONCE = ("Observe", "Cut", "Clamp", "Loosen", "Stop", "Keep", "PickUp", "TakeBack", "Turn",
                "TurnAround", "Change", "IncreaseSpeed", "ReduceSpeed", "Leave", "MoveIn")
V2_VERBS = ("Change", "IncreaseSpeed", "IncreaseSpeedTo", "Stop", "ReduceSpeed", "ReduceSpeedTo")
_LOC_REL = {"in": "in", "on": "on", "under": "under", "beside": "beside"}


def load_frames(path: Path = FRAMES_PATH) -> dict:
    """The 24 verb frames (slots, essential slots, default place relation) from ``data/frames.json``."""
    return json.loads(path.read_text(encoding="utf-8"))["frames"]


# 合上夹钳, 闭合剪刀: a verb of closing whose object is the tool itself; the Command closes it
TOOL_CLOSE_WORDS = ("合上", "合拢", "闭合", "夹紧", "夹上")
TOOL_CLOSES = {"clamp": "Clamp", "scissors": "Cut"}

class FrameBuilder:
    """Clauses → Actions → Command."""

    name = "frame"

    def __init__(self, lexicon: Lexicon, relate: Optional[RelationModel] = None,
                 frames: Optional[dict] = None):
        self.lexicon = lexicon
        self.relate = relate or RelationModel()
        self.frames = frames or load_frames()

    def __call__(self, utt: Utterance) -> Utterance:
        actions: list[Action] = []
        clause_of: list[int] = []
        deixis: Optional[Deixis] = None
        deixis_need: list[tuple[int, str]] = []
        negated = False
        reported: Optional[Entity] = None      # 前面有个包裹，过去看看: the thing a report names
        for ci, clause in enumerate(utt.clauses):
            correcting = bool(actions) and _after_correction(clause, utt)
            built = self.clause_action(clause, utt)
            if built is None:
                if correcting:
                    _overwrite_slots(actions[-1], clause)    # 向前走五米，不对，三米: the slot said again
                else:
                    more = self._more_places(actions[-1] if actions else None, clause)
                    if more is not None:                     # 检查a301、a302和a303: the same verb again
                        actions.append(more)
                        clause_of.append(ci)
                    else:
                        reported = _reported(clause) or reported
                continue
            action, dx, need = built
            if _negated(clause, utt):
                # 不要剪断电线, 别往前走: never the action itself; alone, the order is to halt
                negated = negated or action.verb != "Stop"
                continue
            if correcting:
                # 向前走五米，不，左转: the order said again replaces the one before
                actions.pop()
                clause_of.pop()
                deixis_need = [(k, n) for k, n in deixis_need if k < len(actions)]
                if deixis is not None and not deixis_need:
                    deixis = None
            if need == "anaphor":
                # 走五米然后在那里等: 那里 is where the previous action ended, not a pointing.
                if actions and (actions[-1].target is not None or actions[-1].distance is not None):
                    dx = None
                need = "direction"
            if actions and dx is None and not clause.separated and action.verb == "Move" and \
                    _empty(action) and _only_complement(clause):
                continue    # 退回去, 伸出去: 去/来 after a verb says which way, it is no second Move
            if actions and not clause.separated and actions[-1].verb == "PickUp" and _empty(action) and \
                    [(s.text, utt.clean[s.start - 1]) for c in clause.chunks for s in c.spans] in ([("走", "移")], [("走", "挪")]):
                continue    # 把瓶子移走: the 走 says the thing goes away, the robot does not walk
            if _both_limbs(clause) and action.use == "left_limb" and action.verb not in BOTH_LIMB_VERBS:
                action.use = None
            if reported is not None and not _toward_reported(action, reported):
                reported = None     # an action with a thing or a place of its own: the report is behind
            if actions and not clause.separated and _mergeable(actions[-1], action):
                _merge(actions[-1], action)
            else:
                actions.append(action)
                clause_of.append(ci)
                for use in _joined_uses(clause, action):
                    # 抬起左手和右手: one verb for two limbs is that action once for each
                    twin = copy.deepcopy(action)
                    twin.use = use
                    actions.append(twin)
                    clause_of.append(ci)
            if dx is not None and deixis is None:
                deixis = dx
                deixis_need.append((len(actions) - 1, need))
        if negated and not actions:
            actions.append(Action(verb="Stop"))
            clause_of.append(0)
        keep = _collapse_repeats(actions, [utt.clauses[ci].separated for ci in clause_of])
        remap = {old: new for new, old in enumerate(keep)}
        separated = [utt.clauses[clause_of[k]].separated for k in keep]
        returns = [_says_come_back(utt.clauses[clause_of[k]]) for k in keep]
        actions = [actions[k] for k in keep]
        deixis_need = [(remap[k], n) for k, n in deixis_need if k in remap]
        _ellipsis(actions)
        _go_to_do(actions, separated, {k for k, n in deixis_need if n == "direction"})
        _in_at_the_door(actions)
        _described_spot(actions, self.lexicon)
        _back_to_where_it_set_out(actions, returns)
        needs: list[str] = []
        for k, need in deixis_need:
            if need == "direction" and actions[k].direction is not None:
                continue
            if need == "object.dir" and actions[k].object is not None and actions[k].object.dir:
                continue
            if need == "target.dir" and actions[k].target is not None and actions[k].target.dir:
                continue
            needs.append(need)
        for a in actions:
            for slot in self._missing(a):
                if slot not in needs:
                    needs.append(slot)
        cmd = Command(text=utt.text, actions=actions, deixis=deixis, needs=needs)
        if not actions:
            cmd.error = "no_action"
            cmd.deixis, cmd.needs = None, []
        utt.command = cmd
        return utt

    def _missing(self, a: Action) -> list[str]:
        frame = self.frames[a.verb]
        out = []
        for slot in frame.get("essential", []):
            alts = slot.split("|")
            if getattr(a, "tool_only", False) and alts == ["object"]:
                continue
            if all(getattr(a, s) is None for s in alts):
                out.append(frame.get("need_name", alts[0]))
        if getattr(a, "sideways", False) and a.direction is None and "direction" not in out:
            out.append("direction")
        if getattr(a, "gait_unsaid", False) and a.gait is None:
            out.append("gait")
        return out

    def clause_action(self, clause: Clause, utt: Utterance):
        """The Action of one clause, its deixis and the slot the deixis leaves open; None if no verb."""
        verbs = [s for c in clause.chunks if c.label == "V" for s in c.spans if s.cls in ("v1", "v2")]
        if not verbs:
            flat = [s for c in clause.chunks for s in c.spans]
            ex = [s for s in flat if s.cls == "ex" and s.text in ("有没有", "是否有", "有无")]
            ex += [s for s in flat if s.cls == "ex" and s.text == "有什么" and any(  # where, said before it
                p.cls in ("dem", "dir", "dis_s", "dis_g") and p.end <= s.start for p in flat)]
            implied = _implied_verb(flat)
            if ex and (ex[0].text == "有什么" or any(s.cls in NOUNS for s in flat)):
                # 那里有没有危险品, 前面有什么, 那边有什么: an existence question about a place, an
                # object or a direction asks to look.
                verbs = [Span(ex[0].start, ex[0].start, "v1", "", "Observe", {"relation": "in"}, "rule")]
            elif implied is not None:
                verbs = [Span(flat[0].start, flat[0].start, "v1", "", implied, {}, "rule")]
            else:
                return None
        if any(s.cls == "o" and s.value == "talk" for c in clause.chunks for s in c.spans):
            return None     # 他去哪儿了, 好的收到: talk about actions is not an instruction
        main = _main_verb(verbs)
        if main.source == "rule":
            clause = Clause([Chunk("V", [main])] + clause.chunks, clause.separated)
        vtype = main.value
        all_spans = [s for c in clause.chunks for s in c.spans]
        if vtype in ("IncreaseSpeedTo", "ReduceSpeedTo") and not any(s.cls == "ve" for s in all_spans) and \
                any(s.cls in ("dis_s", "dis_g") for s in all_spans):
            vtype = "Move"      # 降到一楼: down to a place, not a speed
        a = Action(verb=vtype)
        frame = self.frames[vtype]
        said_dir = [s for c in clause.chunks for s in c.spans if s.cls == "dir"]
        if vtype == "Move" and _toward_demonstrative(all_spans):
            said_dir.append(main)   # 往那边前进: the pointing says which way, not 前进's forward
        if main.info.get("direction") and not said_dir:
            a.direction = main.info["direction"]
        for v in verbs:
            if v is main:
                continue
            if v.value in ("IncreaseSpeed",) and a.speed is None:
                a.speed = {"level": "fast"}
            elif v.value in ("ReduceSpeed",) and a.speed is None:
                a.speed = {"level": "slow"}
            elif v.info.get("direction") and a.direction is None and vtype != "TurnAround":
                a.direction = v.info["direction"]
        dx: Optional[Deixis] = None
        need = "direction"
        after_ex = False
        groups: list[tuple[Chunk, bool, bool]] = []   # chunk, after main verb, after 有没有
        # 左边的电线, 右边的房间: a direction before 的 + noun says where that noun lies.
        noun_dirs: dict[int, str] = {}
        dir_of_noun: set[int] = set()
        for k, s in enumerate(all_spans[:-2]):
            prev = all_spans[k - 1] if k else None
            if s.cls == "dir" and all_spans[k + 1].cls == "o" and all_spans[k + 1].value == "de" and \
                    all_spans[k + 2].cls in NOUNS and not (prev is not None and prev.cls == "pre"
                                                           and prev.value in ("toward", "along")):
                noun_dirs[all_spans[k + 2].start] = s.value
                dir_of_noun.add(s.start)
            elif s.cls == "dir" and all_spans[k + 1].cls == "dem" and all_spans[k + 1].start == s.end:
                # 右边那个瓶子, 左边那根红色的电线: the dir says where the noun after the demonstrative lies
                j = k + 2
                while j < len(all_spans) - 1 and j < k + 4 and all_spans[j].cls == "o":
                    j += 1
                if all_spans[j].cls in NOUNS:
                    noun_dirs[all_spans[j].start] = s.value
                    dir_of_noun.add(s.start)
        for c in clause.chunks:
            if c.label == "O":
                if any(s.cls == "ex" for s in c.spans):
                    after_ex = True
                continue
            for s in c.spans:
                if s.cls == "dir" and s.start in dir_of_noun:
                    continue
                if s.cls == "dir" and s.text == "下" and vtype in _XIA_IS_ONCE and any(
                        v.end == s.start for v in verbs):
                    continue    # 拍下, 剪下, 检查下: colloquial 一下, not the direction down
                if s.cls == "dir" and a.direction is None:
                    a.direction = s.value
                elif s.cls == "ang" and a.angle_deg is None:
                    a.angle_deg = s.value
                elif s.cls == "dis" and a.distance is None and "mm_s" not in (s.value or {}):
                    a.distance = dict(s.value)
                elif s.cls == "t" and a.duration_s is None:
                    a.duration_s = s.value
                elif s.cls == "ve" and a.speed is None:
                    a.speed = dict(s.value)
                elif s.cls == "fb" and a.gait is None:
                    a.gait = s.value
                elif s.cls == "use" and a.use is None:
                    a.use = s.value
            if any(s.cls in NOUNS for s in c.spans):
                groups.append((c, c.start > main.start, after_ex))
            # 楼梯那里, 电梯那边: a place demonstrative right after a noun only marks that place.
            dems = [s for k, s in enumerate(c.spans) if s.cls == "dem" and not (
                k and c.spans[k - 1].cls in NOUNS and c.spans[k - 1].end == s.start
                and s.text in _PLACE_DEMS)]
            if dems and dx is None:
                if any(s.cls in NOUNS for s in c.spans) and any(
                        s.cls in NOUNS and s.start > dems[0].start for s in c.spans):
                    dx = Deixis(dems[0].text, "adjective")
                    need = "object.dir" if c.label == "OBJ" else "target.dir"
                else:
                    dx = Deixis(dems[0].text, "pronoun")
                    k = c.spans.index(dems[0])
                    if k and c.spans[k - 1].cls == "pre" and c.spans[k - 1].value == "at":
                        need = "anaphor"    # 在那里: may point back to the place just reached
        if main.info.get("use") and a.use is None:
            a.use = main.info["use"]
        # 沿着走廊走到电梯: the path (沿着) is the target only when nothing else is.
        groups.sort(key=lambda g: g[0].spans[0].cls == "pre" and g[0].spans[0].value == "along")
        for c, after_verb, after_exist in groups:
            before = (a.object, a.target)
            self._fill_group(a, c, vtype, dict(frame, relation=main.info.get("relation") or frame["relation"]),
                             after_verb, after_exist, clause, all_spans)
            d = next((noun_dirs[sp.start] for sp in c.spans if sp.start in noun_dirs), None)
            if d is not None:
                if a.object is not before[0] and a.object is not None:
                    a.object.dir = d
                elif a.target is not before[1] and a.target is not None:
                    a.target.dir = d
        if dx is not None and dx.pos == "adjective":
            if need == "object.dir" and a.object is None and a.target is not None:
                need = "target.dir"
            elif need == "target.dir" and a.target is None and a.object is not None:
                need = "object.dir"
        if vtype == "Move" and a.target is not None and a.target.kind == "object" and \
                utt.clean[main.end:main.end + 1] in ("开", "走") and \
                any(c.label == "OBJ" and c.spans[0].cls == "pre" and c.spans[0].value == "ba" for c in clause.chunks):
            # 把箱子挪开, 把瓶子移走: a walk verb with a 把-object moves that thing out of the way (the
            # robot picks it up, as for 搬开), it does not walk the robot to it
            a.verb, vtype = "PickUp", "PickUp"
            a.object, a.target = Entity(a.target.name, a.target.dir), None
        if vtype == "PickUp" and main.text in ("移开", "挪开") and a.object is None and a.target is None:
            # 往左挪开一点: the robot steps aside; 移开那个箱子 moves a thing out of the way
            a.verb = vtype = "Move"
        if vtype == "Clamp" and main.text in TOOL_CLOSE_WORDS and a.object is None and a.use in TOOL_CLOSES:
            # 合上夹钳, 把剪刀合上: the tool itself is what closes, as the Fist and TwoTogether
            # postures say (Clamp clamp, Cut scissors); there is no thing to ask for
            a.verb = vtype = TOOL_CLOSES[a.use]
            a.tool_only = True
        utmost = next((s.text for s in all_spans if s.cls == "ve" and s.text.startswith("最")), None)
        _verb_rules(a, vtype, utmost=utmost, pointed=dx is not None and dx.pos == "pronoun")
        if a.verb == "Change" and a.gait is None and a.speed is None:
            if not any(s.text.endswith("步态") for s in all_spans):
                return None
            a.gait_unsaid = True    # 换个步态, 切换步态: which one? (the host names them and the one in use)
        if vtype == "Move" and main.text == "横移" and a.target is None and a.direction not in ("left", "right"):
            # 横着走两米 (preprocess: 横移): sideways, but to which side? Ahead is no answer; ask
            a.direction, a.sideways = None, True
        return a, dx, need

    def _fill_group(self, a: Action, c: Chunk, vtype: str, frame: dict, after_verb: bool,
                    after_exist: bool, clause: Clause, all_spans: list[Span]) -> None:
        spans = c.spans
        ordered, _ = arrange(spans, self.relate)
        if not ordered:
            return
        head = ordered[-1]
        mods = ordered[:-1]
        head_name = self._joined(head, spans)
        if not head_name:
            return
        rel = self._relation_after(spans, head[-1])
        as_target = c.label == "DIS"
        if vtype == "Observe":
            as_target = c.label == "DIS" and not after_exist
            if after_exist:
                as_target = False
            if spans[0].cls == "pre" and spans[0].value == "at":
                as_target = True    # 在a306里找钥匙: 在 + noun is where to look
            if all(s.cls in ("dis_s", "dis_g") for s in spans if s.cls not in ("o", "pre", "loc")):
                as_target = True    # 把a301和a302都检查一遍, 把所有房间都检查一遍: places are where to look
        if not frame.get("object") and not as_target:
            as_target = True
        # 把X放进Y: with the object already said, a second noun after the verb is the place.
        if not as_target and a.object is not None and frame.get("target") and a.target is None and after_verb:
            as_target = True
        if not frame.get("target") and as_target:
            if a.object is None and frame.get("object"):
                as_target = False
            else:
                return
        if as_target:
            if a.target is not None and a.target.relation == "from" and vtype in ("Move", "MoveIn") and \
                    not (spans[0].cls == "pre" and spans[0].value == "from"):
                a.target = None     # 从大厅走到电梯: where to go wins over where it starts
            if a.target is not None and a.target.relation == "from" and vtype == "Take" and a.object is not None \
                    and a.object.at is None and not (spans[0].cls == "pre" and spans[0].value == "from"):
                # 把危险品从a506搬到a301, 把钥匙从箱子里拿到a301: where it comes from is where the thing is
                # (as in 把a506的危险品搬到a301), and where it goes is the target
                src = a.target
                a.object.at = Place(name=src.name, kind=src.kind, relation="in", in_=list(src.in_))
                a.target = None
            if a.target is not None:
                if a.object is None and frame.get("object") and vtype not in ("Move", "MoveIn", "Leave"):
                    as_target = False
                else:
                    return
        if as_target:
            prefix = spans[0]
            relation = frame.get("relation", "to")
            if prefix.cls == "pre" and prefix.value == "from":
                relation = "from"
            elif relation not in ("from", "in") and rel is not None:
                relation = "into" if rel == "in" else rel
            kind = self.lexicon.place_kind(self._name(head[-1])) if head[-1].cls != "obj" else "object"
            a.target = Place(name=head_name, kind=kind, relation=relation,
                             in_=[self._name(m[-1]) for m in mods])
        else:
            if a.object is not None:
                return
            at = None
            if mods:
                inner = mods[-1][-1]
                r = self._relation_after(spans, inner) or "in"
                kind = self.lexicon.place_kind(self._name(inner)) if inner.cls != "obj" else "object"
                at = Place(name=self._name(inner), kind=kind, relation=r,
                           in_=[self._name(m[-1]) for m in mods[:-1]])
            a.object = Entity(name=head_name, at=at)

    def _more_places(self, prev: Optional[Action], clause: Clause) -> Optional[Action]:
        """A clause of nothing but places (a302和a303 after 检查a301、) listed after a Move, MoveIn or
        Observe of a place: that action again, for those places (joined as written, like nouns)."""
        if prev is None or prev.verb not in ("Move", "MoveIn", "Observe") or prev.target is None or \
                prev.target.kind == "object" or prev.object is not None:
            return None
        spans = [s for c in clause.chunks for s in c.spans]
        nouns = [s for s in spans if s.cls in ("dis_s", "dis_g")]
        if not nouns or any(s.cls not in ("dis_s", "dis_g") and not (s.cls == "o" and s.value == "conj")
                            for s in spans):
            return None
        more = copy.deepcopy(prev)
        more.target = Place(name=self._joined(nouns, spans), kind=self.lexicon.place_kind(self._name(nouns[0])),
                            relation=prev.target.relation, in_=[])
        return more

    def _joined(self, nouns: list[Span], spans: list[Span]) -> str:
        """Juxtaposed nouns keep the conjunction as written (钥匙和手机)."""
        if len(nouns) == 1:
            return self._name(nouns[0])
        out = self._name(nouns[0])
        for a, b in zip(nouns, nouns[1:]):
            link = "".join(s.text for s in spans if a.end <= s.start and s.end <= b.start)
            out += link + self._name(b)
        return out

    def _relation_after(self, spans: list[Span], noun: Span) -> Optional[str]:
        for k, s in enumerate(spans):
            if s is noun and k + 1 < len(spans) and spans[k + 1].cls == "loc":
                return _LOC_REL.get(spans[k + 1].value)
        return None

    def _name(self, s: Span) -> str:
        """A noun as the spec writes it: room codes lower-case, other names as written."""
        if s.info.get("room"):
            return str(s.value)
        name = s.text
        for w in self.lexicon.no_object:
            if name.endswith(w) and len(name) > len(w):
                name = name[:-len(w)]
        # 房间里, 屋内: the locative is not part of the place's name.
        if s.cls != "obj" and len(name) > 1 and name[-1] in "里内中" and \
                self.lexicon.place_kind(name[:-1]) != "object":
            name = name[:-1]
        return name


def _implied_verb(spans: list[Span]) -> Optional[str]:
    """The verb a terse verbless order means: 向前三米, 左一点, 右臂往左一点 (Move; a limb's is
    its nudge); 向左九十度 (Turn); 1+5步态 (Change). None when the words name no motion."""
    if any(s.cls in NOUNS or s.cls == "dem" for s in spans):
        return None
    if any(s.cls == "use" for s in spans) and any(s.cls == "fb" for s in spans):
        return None
    has_dir = any(s.cls == "dir" for s in spans)
    has_dis = any(s.cls == "dis" and "mm_s" not in (s.value or {}) for s in spans)
    has_ang = any(s.cls == "ang" for s in spans)
    if has_dir and has_dis:
        return "Move"
    if has_dir and has_ang:
        return "Turn"
    if any(s.cls == "fb" for s in spans) and not has_dir:
        return "Change"
    return None


def _main_verb(verbs: list[Span]) -> Span:
    """The verb that names the clause's action: a v1 over a speed-adjusting v2 (走快一点)."""
    for v in verbs:
        if v.value not in ("IncreaseSpeed", "ReduceSpeed"):
            return v
    return verbs[0]


# a superlative that, said of a part, is how high or low, not how fast: 把身体降到最低, 抬到最高
_UTMOST_HEIGHT = {"最高", "最低", "最大", "最小"}


def _verb_rules(a: Action, vtype: str, utmost: Optional[str] = None, pointed: bool = False) -> None:
    """Verb-specific slot rules; ``utmost``: the superlative the speed was said with (最快,
    最低速度), if any; ``pointed``: the clause says where with a demonstrative pronoun (那边)."""
    if vtype in ("IncreaseSpeedTo", "ReduceSpeedTo") and (a.use in _PARTS or a.use == "body") and \
            not (a.speed and "mm_s" in a.speed):
        # 把身体降到最低, 把左臂提到最高: 降到/提到 said of a part move it, not the speed
        a.verb = vtype = "PutDown" if vtype == "ReduceSpeedTo" else "PutUp"
        a.speed = None
    if vtype in ("PutUp", "PutDown") and utmost in _UTMOST_HEIGHT:
        a.speed = None
    if vtype == "Move" and a.speed and "level" in a.speed and not pointed and all(
            getattr(a, f) is None for f in ("use", "object", "target", "direction", "distance",
                                            "angle_deg", "duration_s", "gait")):
        # 快走, 走快点, 慢点走: a speed word on a bare 走 says how fast to go on, not where
        # (快速去那边 goes there fast: the pointing says where)
        a.verb = "IncreaseSpeed" if a.speed["level"] == "fast" else "ReduceSpeed"
        a.speed = None
        return
    if vtype in ("IncreaseSpeed", "ReduceSpeed", "Stop", "Change", "IncreaseSpeedTo", "ReduceSpeedTo"):
        a.distance = None       # 放慢一点: 一点 is how much, not a distance to walk
    if vtype == "MoveBack":
        a.direction = "backward"
    if vtype == "TurnAround":
        a.direction, a.angle_deg = None, None
    if vtype == "IncreaseSpeed" and a.speed and "mm_s" in a.speed:
        a.verb = "IncreaseSpeedTo"
    if vtype == "ReduceSpeed" and a.speed and "mm_s" in a.speed:
        a.verb = "ReduceSpeedTo"
    if vtype in ("IncreaseSpeed", "ReduceSpeed", "Stop") and a.speed and "level" in a.speed:
        a.speed = None
    if vtype == "Change" and a.gait is None and a.speed is not None and "mm_s" not in a.speed:
        # 速度设为50 stays a Change: a speed set to a value, neither up nor down from the present one
        # (as IncreaseSpeedTo it was refused whenever the robot went faster)
        a.verb = "IncreaseSpeedTo" if a.speed.get("level") != "slow" else "ReduceSpeedTo"
        if not utmost:
            # 速度调快: faster than now; 速度调到最快 (utmost) is the fast level itself
            a.verb = "IncreaseSpeed" if a.speed.get("level") == "fast" else "ReduceSpeed"
            a.speed = None


# what a bare 去 / 过去 goes to do, to the thing it names (去拿包裹, 过去剪断电线)
PURPOSE_VERBS = ("PickUp", "Cut", "Clamp", "Take", "TakeOut", "Stretch", "Observe", "PutDown", "Loosen")


def _go_to_do(actions: list[Action], separated: list[bool], pointed: set[int]) -> None:
    """去拿包裹, 用左手去拿包裹, 过去剪断电线: a Move with nowhere to go, said right before (no
    connector between) an action on a thing, goes to that thing; a limb it was said with (用左手,
    用左臂去a306拿包裹) is the action's. Without this the Move asked for a direction (spec rule 9).
    A Move whose way a demonstrative leaves to a pointing (``pointed``: 去那里检查有没有危险品)
    keeps asking."""
    for k in range(len(actions) - 1):
        a, n = actions[k], actions[k + 1]
        if a.verb != "Move" or separated[k + 1] or n.verb not in PURPOSE_VERBS:
            continue
        if a.use not in (None, "body"):        # 用左臂去a306拿包裹: the arm picks up, the robot walks
            n.use = n.use or a.use
            a.use = None
        if k in pointed or any(getattr(a, f) is not None for f in ("target", "direction", "distance", "duration_s",
                                                                   "object")):
            continue
        if n.verb == "Observe" and n.target is not None:
            # 去看看a306, 去看一下a302里面有没有人, 去看看桌子下面: to where the look is (it asked which
            # way, or walked to a thing named 人)
            a.target = Place(name=n.target.name, kind=n.target.kind, relation="to", in_=list(n.target.in_),
                             dir=n.target.dir)
        elif n.object is not None:
            a.target = Place(name=n.object.name, kind="object", relation="to", dir=n.object.dir)


_DOOR_WORDS = ("门口", "门前", "入口", "门外")


def _in_at_the_door(actions: list[Action]) -> None:
    """走到a302门口然后进去, 到会议室门口再进去: going in, with nowhere said, right after going to a
    room's door, goes into that room (it asked for a target)."""
    for k in range(1, len(actions)):
        a, before = actions[k], actions[k - 1].target
        if a.verb != "MoveIn" or not _empty(a) or actions[k - 1].verb != "Move" or before is None:
            continue
        if before.name in _DOOR_WORDS and len(before.in_) == 1:
            room = before.in_[0]
        else:
            room = next((before.name[:-len(w)] for w in _DOOR_WORDS
                         if before.name.endswith(w) and len(before.name) > len(w)), None)
        if room:
            a.target = Place(name=room, kind="indoor", relation="into")


_SPOT_WORDS = ("地方", "地点")


def _described_spot(actions: list[Action], lexicon: Lexicon) -> None:
    """去安全的地方, 把包裹放到安全的地方: a spot told by what it is like, not a place in a place
    (安全 was read as where the 地方 lies, and the planner said 找不到方); named whole, so that
    the planner says it knows no 安全的地方."""
    for a in actions:
        t = a.target
        if t is None or t.name not in _SPOT_WORDS or not t.in_ or \
                any(m.cls in ("dis_s", "dis_g") for w in t.in_ for m in lexicon.match(w)):
            continue
        a.target = dataclasses.replace(t, name="的".join(t.in_) + "的" + t.name, in_=[])


# 回来, 返回, 回去 (走回来 and 退回去 come here as these): back to where the robot came from; 后退 is a step back
_COME_BACK_VERBS = ("回来", "回去", "返回", "返回来", "返回去", "撤回来", "撤回去")
# where the robot goes when it acts: these walk, and these go up to their thing (planning.tasks.facts)
_WALK_VERBS = ("Move", "MoveIn", "MoveBack", "Leave")
_TRIP_VERBS = ("PickUp", "Take", "TakeOut", "Cut", "Clamp", "PutDown", "Loosen")


def _says_come_back(clause: Clause) -> bool:
    verbs = [s.text for c in clause.chunks for s in c.spans if s.cls == "v1"]
    return len(verbs) == 1 and verbs[0] in _COME_BACK_VERBS


def _back_to_where_it_set_out(actions: list[Action], returns: list[bool]) -> None:
    """去a306然后回来, 前进三米再走回来, 把包裹拿过来: after the robot has gone somewhere in the same
    instruction, its 回来 goes back to where it set out (刚才的位置, which the planner reads as where the
    Command found the robot); it was a step of a metre back. 后退 stays a step, and so does a 回来 after
    nothing that went anywhere (左转然后回来) or said alone."""
    went = False
    for a, back in zip(actions, returns):
        if back and went and a.verb == "MoveBack" and a.target is None and a.object is None and a.distance is None:
            a.target = Place(name="刚才的位置", kind="indoor", relation="to")
        went = went or goes_somewhere(a)


def goes_somewhere(a: Action) -> bool:
    """Whether the robot leaves where it stands for ``a``: a walk (not a limb's), a trip up to a thing
    to take or cut it, or a look at a place (检查a306 goes there); 出去 (a bare Leave) goes out."""
    return a.verb in _WALK_VERBS and a.use is None and (not _empty(a) or a.verb == "Leave") \
        or a.verb in _TRIP_VERBS and a.object is not None or a.verb == "Observe" and a.target is not None


def _toward_demonstrative(spans) -> bool:
    """向那边, 往这个方向, 朝那里: a demonstrative right after a preposition of direction."""
    return any(p.cls == "pre" and p.value == "toward" and d.cls == "dem" and d.start == p.end
               for p, d in zip(spans, spans[1:]))


# no thing to go up to: 前方有障碍物，绕过去 goes round it
_NOT_GOALS = ("障碍物", "障碍", "障碍物体")


def _reported(clause: Clause) -> Optional[Entity]:
    """The thing a clause with no verb reports (前方发现可疑物品, 前面有个包裹, 左边有人), with the
    way it lies; None when it names no one thing, or a place or a pointing word (那边有个包裹:
    the pointing is the Move's)."""
    spans = [s for c in clause.chunks for s in c.spans]
    things = [s for s in spans if s.cls == "obj"]
    if len(things) != 1 or things[0].value in _NOT_GOALS or any(s.cls in ("dem", "dis_s", "dis_g") for s in spans):
        return None
    return Entity(name=things[0].value, dir=next((s.value for s in spans if s.cls == "dir"), None))


def _toward_reported(a: Action, thing: Entity) -> bool:
    """Fill ``a`` with the thing just reported, when it says none of its own: 靠近 / 过去 goes up to
    it, 观察 / 看看 looks at it, 拿起来 picks it up. False when ``a`` has a thing or place of its own."""
    if a.verb == "Move" and _empty(a):
        a.target = Place(name=thing.name, kind="object", relation="to", dir=thing.dir)
    elif a.verb == "Observe" and a.object is None and a.target is None and a.direction is None:
        a.object = Entity(name=thing.name, dir=thing.dir)
    elif a.verb in OBJECT_ELLIPSIS_VERBS and a.object is None and a.target is None:
        a.object = Entity(name=thing.name, dir=thing.dir)
    elif a.object is not None or a.target is not None:
        return False
    return True


def _empty(a: Action) -> bool:
    return all(getattr(a, f) is None for f in ("use", "object", "target", "direction", "distance",
                                                "angle_deg", "duration_s", "speed", "gait"))


_SLOTS = ("use", "object", "target", "direction", "distance", "angle_deg", "duration_s", "speed", "gait")
_COMPLEMENTS = ("去", "来", "过去", "过来")


_PARTS = {"left_limb", "right_limb"} | {f"leg_{i}" for i in range(1, 7)}

# A negator right before the verb (adverbs and a direction may stand between): 不(要), 别, 千万别,
# 不许, 禁止 ... 不停/不断 (on and on) say the opposite and are not matched.
_NEGATION = re.compile(r"(?:不|别|勿|甭|禁止|不准|不许|不能|不用|不必|无需|无须)(?:再|先|要|乱|继续|马上|立刻|立即)*"
                       r"(?:[往向朝]?[前后左右上下东南西北]+[边面方]?)?$")
# A clause that takes back the one before it: 向前走五米，不对，三米
_CORRECTIONS = {"不", "不对", "不是", "错了", "说错了", "我说错了", "更正", "纠正", "纠正一下", "改成", "改为",
                "重说", "我是说", "不对不对"}


def _clause_start(clause: Clause) -> int:
    return min((s.start for c in clause.chunks for s in c.spans), default=0)


def _negated(clause: Clause, utt: Utterance) -> bool:
    """Whether the clause's first verb comes right after a negator, within its comma-delimited part."""
    verbs = [s for c in clause.chunks for s in c.spans if s.cls in ("v1", "v2")]
    if not verbs:
        return False
    before = utt.clean[:verbs[0].start]
    return bool(_NEGATION.search(before[before.rfind(",") + 1:]))


def _after_correction(clause: Clause, utt: Utterance) -> bool:
    """Whether the comma-delimited part just before this clause is a correction (不对, 不, 说错了)."""
    i = utt.clean.rfind(",", 0, _clause_start(clause))
    if i < 0:
        return False
    return utt.clean[utt.clean.rfind(",", 0, i) + 1:i].strip() in _CORRECTIONS


def _overwrite_slots(a: Action, clause: Clause) -> None:
    """A verbless correction's numbers and direction replace the action's own; a direction said
    with the action's object or target again (不对，左边的电线) is that noun's."""
    spans = [s for c in clause.chunks for s in c.spans]
    nouns = {s.value for s in spans if s.cls in NOUNS}
    for s in spans:
        if s.cls == "dir" and nouns:
            for noun in (a.object, a.target):
                if noun is not None and noun.name in nouns:
                    noun.dir = s.value
        elif s.cls == "dis" and "mm_s" not in (s.value or {}):
            a.distance = dict(s.value)
        elif s.cls == "ang":
            a.angle_deg = s.value
        elif s.cls == "t":
            a.duration_s = s.value
        elif s.cls == "ve":
            a.speed = dict(s.value)
        elif s.cls == "dir":
            a.direction = s.value


def _joined_uses(clause: Clause, action: Action) -> list[str]:
    """The other limbs or legs a limb action's clause joins to its ``use`` with 和/与/跟
    (左手和右手, 1号腿和2号腿), in order; none for a tool beside its limb (左手的夹钳)."""
    if action.verb not in LIMB_VERBS or action.use not in _PARTS:
        return []
    spans = [s for c in clause.chunks for s in c.spans if s.cls == "use" or (s.cls == "o" and s.value == "conj")]
    if _both_limbs(clause) and action.use == "left_limb":
        return ["right_limb"]       # 把两只手都抬起来: both limbs
    out: list[str] = []
    for prev, s in zip(spans, spans[1:]):
        if prev.cls == "o" and s.cls == "use" and s.value in _PARTS and s.value != action.use and s.value not in out:
            out.append(s.value)
    return out


# limb verbs that both limbs do, each on its own (举起双臂); another (用两只手抓住箱子) is done by
# the limb the planner gives it, with its tool
BOTH_LIMB_VERBS = ("PutUp", "PutDown", "Keep", "TakeBack", "Stretch")


def _both_limbs(clause: Clause) -> bool:
    """The clause names both limbs in one word (双手, 两只手: lexicon ``both_limbs``)."""
    return any(s.cls == "use" and s.info.get("both") for c in clause.chunks for s in c.spans)


def _only_complement(clause: Clause) -> bool:
    verbs = [s for c in clause.chunks for s in c.spans if s.cls in ("v1", "v2")]
    return bool(verbs) and all(v.text in _COMPLEMENTS for v in verbs)


def _mergeable(prev: Action, cur: Action) -> bool:
    """到a306房间去, 下楼去大厅: two motion verbs of one action (spec rule 6) → one Move,
    when no slot is said twice."""
    if prev.verb == "MoveBack" and cur.verb == "Move" and cur.target is not None and \
            prev.target is None and prev.distance is None and cur.direction is None and cur.distance is None:
        return True     # 后退到门口, 退回到起点: back to a place, one action
    moves = ("Move",)
    if prev.verb not in moves or cur.verb not in moves:
        return False
    if _empty(cur) or _empty(prev):
        return True
    if prev.target is not None and prev.target.relation == "from" and cur.target is not None and \
            cur.target.relation != "from" and _empty(Action(verb=prev.verb, target=None, use=prev.use,
                                                             speed=prev.speed, gait=prev.gait)):
        return True     # 从东门出发去图书馆: the start and the goal of one walk
    return prev.target is None and cur.target is not None and prev.distance is None and \
        all(getattr(prev, f) is None or getattr(cur, f) is None for f in _SLOTS)


def _merge(prev: Action, cur: Action) -> None:
    if prev.target is not None and prev.target.relation == "from" and cur.target is not None:
        prev.target = cur.target
    for f in ("use", "object", "target", "direction", "distance", "angle_deg", "duration_s",
              "speed", "gait"):
        if getattr(prev, f) is None:
            setattr(prev, f, getattr(cur, f))


def _collapse_repeats(actions: list[Action], separated: list[bool]) -> list[int]:
    """Indices of the actions to keep: an immediate (v2) order said again in a row is one order
    (停停停, 快点快点), and so is any order repeated without a pause (前进前进)."""
    keep: list[int] = []
    for k, a in enumerate(actions):
        if keep and (a.verb in V2_VERBS or not separated[k]) and \
                actions[keep[-1]].to_json() == a.to_json():
            continue
        keep.append(k)
    return keep


def _ellipsis(actions: list[Action]) -> None:
    """Spec rule 5: a limb action without ``use``/``object`` inherits them from the one before."""
    for prev, a in zip(actions, actions[1:]):
        if a.verb in LIMB_VERBS and prev.verb in LIMB_VERBS and a.use is None:
            a.use = prev.use
        if a.verb in OBJECT_ELLIPSIS_VERBS and a.object is None and prev.object is not None:
            a.object = Entity(prev.object.name, prev.object.dir, prev.object.at)
