"""Stage 3: relations between the nouns of a chunk and the rearrangement (target last)."""
from interaction.language import default_language, parse
from interaction.language.relations import FEATURES, RelationModel, arrange, pair_features
from interaction.language.utterance import Span


def _spans(*items):
    out, pos = [], 0
    for text, cls in items:
        out.append(Span(pos, pos + len(text), cls, text, "de" if text == "的" else None))
        pos += len(text)
    return out


def test_table7_features():
    spans = _spans(("a306房间", "dis_s"), ("里", "loc"), ("的", "o"), ("危险品", "obj"))
    f = dict(zip(FEATURES, pair_features(spans, 0, 3)))
    assert f["de_between"] and f["front_then_dir"] and f["front_dir_de"] and not f["front_then_in"]


def test_former_modifies_latter_target_last():
    spans = _spans(("新主楼", "dis_g"), ("a306房间", "dis_s"), ("里", "loc"), ("的", "o"), ("危险品", "obj"))
    ordered, rels = arrange(spans, default_language().frame.relate)
    assert [g[0].text for g in ordered] == ["新主楼", "a306房间", "危险品"]
    assert {r for _, _, r in rels} == {"former_modifies_latter"}


def test_latter_modifies_former_is_moved_before():
    spans = _spans(("危险品", "obj"), ("在", "pre"), ("a306房间", "dis_s"), ("里", "loc"))
    ordered, _ = arrange(spans, RelationModel())
    assert [g[0].text for g in ordered] == ["a306房间", "危险品"]


def test_juxtaposed_nouns_stay_together():
    spans = _spans(("钥匙", "obj"), ("和", "o"), ("手机", "obj"))
    ordered, _ = arrange(spans, default_language().frame.relate)
    assert [[s.text for s in g] for g in ordered] == [["钥匙", "手机"]]
    assert parse("拿起钥匙和手机").actions[0].object.name == "钥匙和手机"


def test_object_location_becomes_at():
    a = parse("把新主楼a306房间里的危险品放进防爆罐").actions[0]
    assert a.object.name == "危险品"
    assert (a.object.at.name, a.object.at.in_, a.object.at.relation) == ("a306", ["新主楼"], "in")
    a = parse("拿起桌子上的杯子").actions[0]
    assert (a.object.name, a.object.at.name, a.object.at.kind, a.object.at.relation) == \
        ("杯子", "桌子", "object", "on")


def test_carried_from_a_place_to_another_keeps_both():
    """把危险品从a506搬到a301: the place it comes from is where the thing is (as 把a506的危险品搬到a301
    says it), the place it goes to the target; the second place was dropped. A container taken out
    of (从箱子里取出) stays the target, and a walk from one place to another goes to the second."""
    for text in ("把危险品从a506搬到a301", "从a506把危险品搬到a301", "把危险品从a506拿到a301", "把a506的危险品搬到a301"):
        (a,) = parse(text).actions
        assert (a.verb, a.object.name, a.object.at.name, a.object.at.relation) == ("Take", "危险品", "a506", "in"), text
        assert (a.target.name, a.target.relation) == ("a301", "to"), text
    (a,) = parse("把包裹从大厅带回起点").actions
    assert (a.object.at.name, a.target.name) == ("大厅", "起点")
    (a,) = parse("把钥匙从箱子里拿到a301").actions      # as 把箱子里的钥匙拿到a301
    assert (a.object.at.name, a.object.at.kind, a.object.at.relation, a.target.name) == ("箱子", "object", "in", "a301")
    (a,) = parse("从箱子里取出钥匙").actions
    assert (a.verb, a.object.at, a.target.name, a.target.relation) == ("TakeOut", None, "箱子", "from")
    (a,) = parse("从大厅走到电梯").actions
    assert (a.verb, a.target.name, a.target.relation) == ("Move", "电梯", "to")
