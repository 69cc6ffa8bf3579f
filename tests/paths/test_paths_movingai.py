"""The movingai reader: real benchmark files parse; malformed ones raise MapFormatError."""
from pathlib import Path

import pytest

from planning.paths import MapFormatError, load_map, load_scenarios, parse_map, sample_indices
from planning.paths.movingai import dump_map

DATA = Path(__file__).resolve().parents[3] / "shared" / "data" / "movingai"
if not DATA.exists():
    DATA = Path("/work/shared/data/movingai")


def test_real_maps_parse_with_their_sizes():
    den = load_map(DATA / "den312d.map")
    assert den.shape == (81, 65)
    room = load_map(DATA / "8room_000.map")
    assert room.shape == (512, 512)
    # 'T' (trees) and '@' are blocked, '.' free: counts from the file
    text = (DATA / "den312d.map").read_text()
    body = "".join(text.splitlines()[4:])
    assert int(den.sum()) == body.count("@") + body.count("T")


def test_scenarios_read_rows_and_columns_in_order():
    scen = load_scenarios(DATA / "den312d.map.scen")
    assert len(scen) == 320
    first = scen[0]
    # "0 maps/dao/den312d.map 65 81 10 11 13 12 3.41421": x is the column, y the row
    assert first.start == (11, 10) and first.goal == (12, 13)
    assert first.optimal == pytest.approx(3.41421)
    den = load_map(DATA / "den312d.map")
    assert not den[first.start] and not den[first.goal]


def test_sample_indices_are_floor_i_s_over_n():
    assert sample_indices(10, 3) == [0, 3, 6]
    assert sample_indices(5, None) == [0, 1, 2, 3, 4]
    assert sample_indices(5, 50) == [0, 1, 2, 3, 4]


@pytest.mark.parametrize("text,fragment", [
    ("height 2\nwidth 2\nmap\n..\n..\n", "type"),
    ("type octile\nheight 2\nwidth 2\n..\n..\n", "bad header line"),
    ("type octile\nheight 3\nwidth 2\nmap\n..\n..\n", "3 rows"),
    ("type octile\nheight 2\nwidth 3\nmap\n...\n..\n", "2 cells"),
    ("type octile\nheight 2\nwidth 2\nmap\n.x\n..\n", "unknown cell"),
    ("type octile\nheight two\nwidth 2\nmap\n..\n..\n", "integers"),
    ("type hex\nheight 2\nwidth 2\nmap\n..\n..\n", "octile"),
])
def test_malformed_maps_raise(text, fragment):
    with pytest.raises(MapFormatError) as exc:
        parse_map(text, "bad.map")
    assert fragment in str(exc.value)


def test_malformed_scenario_and_missing_file(tmp_path):
    p = tmp_path / "x.map.scen"
    p.write_text("version 1\n0\tm.map\t4\t4\t1\t1\n")
    with pytest.raises(MapFormatError, match="fields"):
        load_scenarios(p)
    with pytest.raises(MapFormatError, match="cannot read"):
        load_map(tmp_path / "missing.map")


def test_dump_and_parse_round_trip():
    den = load_map(DATA / "den312d.map")
    assert (parse_map(dump_map(den)) == den).all()


def test_crlf_and_swamp_cells_are_accepted():
    grid = parse_map("type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n.SG\r\n@TW\r\n")
    assert grid.tolist() == [[False, False, False], [True, True, True]]
