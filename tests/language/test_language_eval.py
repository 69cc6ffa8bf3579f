"""Frame accuracy on the pattern-disjoint test split, and the layer metrics the eval prints."""
from interaction.language import default_language
from interaction.language.baseline import KeywordBaseline
from interaction.language.corpus import read_corpus
from interaction.language.evaluate import frame_scores, layer_scores


def test_frame_accuracy_on_unseen_patterns_beats_baseline():
    recs = read_corpus("test")[:300]
    full = frame_scores(default_language(), recs)["frame_accuracy"]
    baseline = KeywordBaseline()
    base = sum(baseline.parse(r["text"]).to_json() == r["command"] for r in recs) / len(recs)
    assert full >= 0.95
    assert full > base + 0.5


def test_layer_scores_are_high():
    ls = layer_scores(default_language(), read_corpus("dev")[:150])
    for layer in ("l1", "l2", "l3"):
        assert ls[layer][0]["f1"] >= 0.9, layer
    assert ls["svm"]["accuracy"] >= 0.9
