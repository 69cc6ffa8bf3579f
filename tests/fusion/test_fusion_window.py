"""The fusion window: both edges, best score, bounded history."""
import pytest

from interaction.fusion import FusionWindow


def test_both_edges_are_inside_and_just_beyond_is_outside():
    w = FusionWindow()          # 2 s before the start, 2 s after the end
    t0, t1 = 10.0, 11.5
    assert w.bounds(t0, t1) == (8.0, 13.5)
    assert w.inside(8.0, t0, t1) and w.inside(13.5, t0, t1)
    assert not w.inside(7.99, t0, t1) and not w.inside(13.51, t0, t1)


@pytest.mark.parametrize("t, counted", [(7.99, False), (8.0, True), (10.7, True), (13.5, True), (13.51, False)])
def test_select_only_counts_postures_inside(t, counted):
    w = FusionWindow()
    w.add("1Left", t, score=0.9)
    chosen = w.select(10.0, 11.5)
    assert (chosen is not None) == counted
    if counted:
        assert chosen.posture == "1Left" and chosen.direction == "left"


def test_the_edge_survives_float_arithmetic():
    w = FusionWindow(before_s=0.3, after_s=0.1)
    w.add("1Right", 0.1 + 0.2 - 0.3)     # 5.5e-17, i.e. t0 - before_s computed differently
    assert w.select(0.3, 0.3) is not None


def test_best_score_wins_and_ties_go_to_the_latest():
    w = FusionWindow()
    w.add("1Left", 9.0, score=0.6)
    w.add("PalmRight", 10.0, score=0.95)
    w.add("1Right", 11.0, score=0.8)
    assert w.select(10.0, 10.5).posture == "PalmRight"
    w.add("PalmLeft", 12.0, score=0.95)
    assert w.select(10.0, 10.5).posture == "PalmLeft"


def test_only_deictic_postures_are_kept():
    w = FusionWindow()
    assert w.add("1Up", 1.0) is None and w.add("OK", 1.0) is None
    assert len(w) == 0
    assert w.add({"posture": "1Left", "score": 0.4}, 1.0).score == 0.4


def test_custom_edges():
    w = FusionWindow(before_s=0.5, after_s=0.0)
    w.add("1Left", 9.4)
    assert w.select(10.0, 11.0) is None
    w.add("1Right", 11.0)
    assert w.select(10.0, 11.0).posture == "1Right"


def test_history_is_bounded_in_length_and_age():
    w = FusionWindow(maxlen=8, horizon_s=10.0)
    for i in range(100):
        w.add("1Left" if i % 2 else "1Right", float(i))
    assert len(w) == 8
    w.add("1Right", 1000.0)
    assert len(w) == 1


def test_a_held_posture_is_one_sighting_spanning_its_frames():
    w = FusionWindow(merge_gap_s=0.5)
    for i in range(50):                      # 1Left held from t=0 to t=4.9, 10 frames/s
        w.add({"posture": "1Left", "score": 0.5 + i / 100}, i / 10)
    assert len(w) == 1
    held = w.select(6.0, 7.0)                # the window opens at 4.0: the hold reaches into it
    assert (held.t, held.t_end, held.score) == (0.0, 4.9, 0.99)
    assert w.select(7.0, 8.0) is None        # opens at 5.0, after the hand came down
    w.add("1Left", 6.0)                      # 1.1 s later: a new pointing, not the same hold
    assert len(w) == 2


def test_bad_windows_raise():
    with pytest.raises(ValueError):
        FusionWindow(before_s=-1)
    with pytest.raises(ValueError):
        FusionWindow().bounds(2.0, 1.0)
