"""Scenes: built, changed, written back and read again; bad input as the CLI reports it."""
import json

import numpy as np
import pytest

import carom
from conftest import THREE_CUSHION, cli_error


def test_round_trip_through_a_file(tmp_path, three_cushion):
    three_cushion.save(tmp_path / "a.json")
    again = carom.Scene.load(tmp_path / "a.json")
    assert again == three_cushion
    assert again.to_dict() == json.loads(THREE_CUSHION.read_text())
    a, b = carom.simulate(three_cushion), carom.simulate(again)
    assert np.array_equal(a["white"].array(), b["white"].array())


def test_dict_and_keywords_build_the_file_scene(three_cushion):
    d = json.loads(THREE_CUSHION.read_text())
    assert carom.Scene(d) == three_cushion
    assert carom.Scene(**d) == three_cushion
    assert carom.Scene.from_json(THREE_CUSHION.read_text()) == three_cushion
    assert carom.Scene(d).source == "<dict>" and three_cushion.source == str(THREE_CUSHION)


def test_what_the_reader_made_of_it(three_cushion):
    assert three_cushion.ball_ids == ["white", "yellow", "red"]
    assert three_cushion.cue_ball == "white" and three_cushion.has_shot
    assert three_cushion.table["length"] == 2.54 and three_cushion.table["ball_radius"] == 0.03275
    p = three_cushion.params
    assert p["mu_cloth"] == pytest.approx(0.069) and np.isnan(p["e_rail"])
    white = three_cushion.struck_state()["white"]
    assert np.hypot(white.vx, white.vy) > 0.5 and white.phase == "sliding"
    assert three_cushion.initial_state()["white"].vx == 0.0


def test_changing_physics_and_laws(three_cushion):
    fast = three_cushion.with_params(mu_cloth=0.2)
    assert fast.params["mu_cloth"] == 0.2 and three_cushion.params["mu_cloth"] != 0.2
    assert fast.to_dict()["physics"]["params"]["mu_cloth"] == 0.2
    railed = three_cushion.with_law("rail_constant", e=0.75)
    assert [l["name"] for l in railed.laws] == ["rail_constant"]
    assert railed.laws[0]["params"]["e"] == 0.75 and railed.laws[0]["kind"] == "cushion_impact"
    again = railed.with_law("rail_constant", e=0.8)
    assert len(again.laws) == 1 and again.laws[0]["params"]["e"] == 0.8
    assert railed.without_law("rail_constant").laws == []
    a, b = carom.simulate(three_cushion), carom.simulate(railed)
    assert a.rest_time != b.rest_time
    assert three_cushion.with_params(e_rail=0.7).with_params(e_rail=None) == three_cushion.replace(
        physics=dict(three_cushion.to_dict()["physics"], params={}))
    slow = three_cushion.with_shot(speed=1.0)
    assert "stroke_force" not in slow.to_dict()["shot"] and slow.to_dict()["shot"]["speed"] == 1.0
    assert three_cushion.with_frames(fps=50).fps == 50


BAD = [
    ("overlap", lambda d: d["balls"][1].update(pos=d["balls"][0]["pos"]), r'balls "white" and "yellow" overlap'),
    ("unknown key", lambda d: d["shot"].update(sped=2.0), r"shot.sped"),
    ("out of bounds", lambda d: d.setdefault("physics", {}).setdefault("params", {}).update(mu_cloth=3.0),
     r"physics.params.mu_cloth"),
    ("unknown law", lambda d: d.setdefault("physics", {}).update(effects=[{"name": "table_slop"}]),
     r"physics.effects\[0\]"),
    ("off the table", lambda d: d["balls"][2].update(pos=[9.0, 0.5]), r'ball "red" at .* is off the table'),
    ("cue point", lambda d: d["shot"].update(cue_point="XX"), r"shot.cue_point"),
]


@pytest.mark.parametrize("name,change,key", BAD, ids=[b[0] for b in BAD])
def test_bad_input_is_a_value_error_naming_the_key_as_the_cli_does(cli, tmp_path, name, change, key):
    d = json.loads(THREE_CUSHION.read_text())
    change(d)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(d))
    with pytest.raises(ValueError, match=key) as exc:
        carom.Scene(d)
    assert str(exc.value).startswith("<dict>: ") and "\n" not in str(exc.value)
    # the same scene from a file: the very line `carom simulate` prints
    with pytest.raises(ValueError) as from_file:
        carom.Scene.load(path)
    proc = cli("simulate", path, check=False)
    assert proc.returncode == 1
    assert str(from_file.value) == cli_error(proc)


def test_changes_are_checked_too(three_cushion):
    with pytest.raises(ValueError, match=r"physics.params.mu_cloth"):
        three_cushion.with_params(mu_cloth=-1)
    with pytest.raises(ValueError, match=r"physics.effects\[0\].*slope_q"):
        three_cushion.with_law("table_slope", slope_q=0.1)
    with pytest.raises(ValueError, match=r"physics.effects: no law \"spin_drag\""):
        three_cushion.without_law("spin_drag")


def test_missing_and_malformed_files(cli, tmp_path):
    with pytest.raises(ValueError, match=r"nowhere.json: cannot open"):
        carom.Scene.load(tmp_path / "nowhere.json")
    bad = tmp_path / "broken.json"
    bad.write_text('{"table": {"preset": "han2005"}, "balls": [')
    with pytest.raises(ValueError) as exc:
        carom.Scene.load(bad)
    assert str(exc.value) == cli_error(cli("simulate", bad, check=False))
    assert "broken.json" in str(exc.value)
