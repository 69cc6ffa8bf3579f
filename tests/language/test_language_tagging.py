"""Stage 2: the cascaded CRFs over the lexicon floor (classes, chunks, clauses)."""
from interaction.language import default_language
from interaction.language.crf import bmewo, decode
from interaction.language.pipeline import Language


def test_bmewo_roundtrip():
    tags = bmewo(1, "pre") + bmewo(1, "dir") + ["O"] + bmewo(3, "obj")
    assert decode(tags) == [(0, 1, "pre"), (1, 2, "dir"), (3, 6, "obj")]


def test_models_ship_and_all_layers_load():
    lang = default_language()
    assert lang.pipe_names == ["preprocess", "classes", "chunks", "clauses", "frame"]
    for layer in ("l1", "l2", "l3"):
        assert lang.tagger.has(layer)
    assert lang.frame.relate.model is not None


def test_character_level_classes_fix_jieba_segmentation():
    u = default_language()("左转，然后向前走两步")
    classes = [(s.text, s.cls) for s in u.spans]
    assert ("左转", "v1") in classes and ("前", "dir") in classes and ("走", "v1") in classes
    assert len(u.l1) == len(u.clean)


def test_crf_finds_an_object_the_lexicon_does_not_know():
    u = default_language()("把灭火毯放进防爆罐")
    objs = [s for s in u.spans if s.cls == "obj"]
    assert [s.text for s in objs] == ["灭火毯", "防爆罐"]
    assert "lexicon" not in {objs[0].source}


def test_lexicon_facts_survive_the_crf():
    u = default_language()("向前快速走5米")
    assert [(s.text, s.cls) for s in u.spans] == [("向", "pre"), ("前", "dir"), ("快速", "ve"),
                                                   ("走", "v1"), ("5米", "dis")]


def test_chunks_and_clauses():
    u = default_language()("去a306房间拿易燃物")
    assert [[c.label for c in cl.chunks] for cl in u.clauses] == [["V", "DIS"], ["V", "OBJ"]]
    u = default_language()("检查室内有没有火焰")
    labels = [c.label for c in u.chunks]
    assert labels == ["V", "DIS", "O", "OBJ"]


def test_ablation_configurations_still_parse():
    for layers in ((), ("l1",), ("l2", "l3"), ("l1", "l2", "l3", "svm")):
        cmd = Language(layers=layers).parse("把那边的包裹快速放进防爆罐")
        assert cmd.actions[0].verb == "Take"
        assert cmd.actions[0].target.name == "防爆罐"
