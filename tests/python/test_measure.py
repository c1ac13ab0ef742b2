"""Measurements: every format compare reads, as arrays; synth as the CLI makes it."""
import csv
import io

import numpy as np
import pytest

import carom
from conftest import SCENES, THREE_CUSHION

MEASURED = SCENES / "han2005_three_cushion_measured.csv"


def test_carom_csv_into_arrays():
    m = carom.read_measurement(MEASURED)
    assert m.format == "carom" and set(m.ball_ids) == {"white", "yellow", "red"}
    rows = list(csv.DictReader(io.StringIO(MEASURED.read_text())))
    assert m.sample_count == sum(1 for r in rows if r["x"] not in ("", "nan", "NaN"))
    white = [r for r in rows if r["ball"] == "white" and r["x"] not in ("", "nan", "NaN")]
    white.sort(key=lambda r: float(r["t"]))
    w = m["white"]
    assert np.array_equal(w.t, [float(r["t"]) for r in white])
    assert np.array_equal(w.x, [float(r["x"]) for r in white])
    assert np.array_equal(w.y, [float(r["y"]) for r in white])


def test_synth_equals_the_cli(cli, tmp_path, three_cushion):
    cli("synth", THREE_CUSHION, "--effect", "rail_constant:e=0.75", "--effect", "e_ball=0.9", "--noise", 0.001,
        "--fps", 60, "--drop", 0.05, "--seed", 3, "--round", 0.001, "-o", tmp_path / "m.csv")
    m = carom.synth(three_cushion, {"rail_constant": {"e": 0.75}, "e_ball": 0.9}, noise=0.001, fps=60, drop=0.05,
                    seed=3, round=0.001)
    assert m.to_csv() == (tmp_path / "m.csv").read_text()
    same = carom.synth(three_cushion, ["rail_constant:e=0.75", "e_ball=0.9"], noise=0.001, fps=60, drop=0.05, seed=3,
                       round=0.001)
    assert same.to_csv() == m.to_csv()


@pytest.mark.parametrize("fmt", ["carom", "tracker", "kinovea", "mywebsport"])
def test_every_writable_format_reads_back(tmp_path, three_cushion, fmt):
    m = carom.synth(three_cushion, noise=0.0005, fps=50, seed=2, round=0.001)
    path = tmp_path / ("m.json" if fmt == "mywebsport" else "m.txt" if fmt == "tracker" else "m.csv")
    m.to_csv(path, format=fmt)
    back = carom.read_measurement(path, table=(2.84, 1.42))
    assert back.format == fmt
    for ball in m.ball_ids:
        assert np.allclose(back[ball].t, m[ball].t, atol=1e-3)
        assert np.allclose(back[ball].x, m[ball].x, atol=2e-4) and np.allclose(back[ball].y, m[ball].y, atol=2e-4)


def test_pixel_tracks_through_the_corners(tmp_path):
    text = ("# corners_px: 100 800, 1520 800, 1520 90, 100 90\n"
            "t,ball,u,v\n0,white,100,800\n0.02,white,810,445\n0,red,1520,90\n")
    m = carom.Measurement.parse(text, "px.csv", table=(2.84, 1.42))
    assert m.format == "pixel"
    assert m["white"].x[0] == pytest.approx(0.0, abs=1e-9) and m["white"].y[0] == pytest.approx(0.0, abs=1e-9)
    assert m["white"].x[1] == pytest.approx(1.42, abs=1e-6) and m["white"].y[1] == pytest.approx(0.71, abs=1e-6)
    assert m["red"].x[0] == pytest.approx(2.84) and m["red"].y[0] == pytest.approx(1.42)
    same = carom.Measurement.parse("t,ball,u,v\n0,white,100,800\n", "px.csv", format="pixel",
                                   corners=[100, 800, 1520, 800, 1520, 90, 100, 90])
    assert same["white"].x[0] == pytest.approx(0.0, abs=1e-9)


def test_arrays_in_and_bad_measurements():
    t = np.linspace(0, 1, 11)
    m = carom.Measurement.from_arrays({"white": (t, 0.5 + 0.1 * t, np.full(11, 0.3))})
    assert np.array_equal(m["white"].t, t) and m.sample_count == 11
    gap = carom.Measurement.from_arrays({"white": (t, np.where(t == 0.5, np.nan, t), t)})
    assert gap.sample_count == 10 and list(gap["white"].gaps) == [0.5]
    with pytest.raises(ValueError, match=r"^bad.csv:3"):
        carom.Measurement.parse("t,ball,x,y\n0,white,0.5,0.5\nzz,white,0.5,0.5\n", "bad.csv")
    with pytest.raises(ValueError, match=r"format.*carom"):
        carom.Measurement.parse("t,ball,x,y\n", "x.csv", format="caroom")
    with pytest.raises(ValueError, match=r"nothing.csv"):
        carom.read_measurement("nothing.csv")


def test_synth_bad_effects_name_the_argument(cli, tmp_path, three_cushion):
    with pytest.raises(ValueError, match=r"^effects: .*rail_constnt.*did you mean \"rail_constant\""):
        carom.synth(three_cushion, {"rail_constnt": {"e": 0.7}})
    with pytest.raises(ValueError, match=r"^fps: "):
        carom.synth(three_cushion, fps=0)
    # the CLI says the same of the same spec, naming its flag
    proc = cli("synth", THREE_CUSHION, "--effect", "rail_constnt:e=0.7", "-o", tmp_path / "m.csv", check=False)
    assert proc.returncode == 1 and "rail_constnt" in proc.stderr and "--effect" in proc.stderr
