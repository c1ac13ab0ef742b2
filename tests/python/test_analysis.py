"""compare, fit, diagnose, empirical and laws: the same content as the CLI's report files."""
import csv
import io

import numpy as np
import pytest

import carom
from conftest import REAL3C, SCENES, THREE_CUSHION, load_json, untimed

MEASURED = SCENES / "han2005_three_cushion_measured.csv"


def test_compare_returns_report_json(cli, tmp_path, three_cushion):
    cli("compare", THREE_CUSHION, MEASURED, "--report", tmp_path / "cli", "--fit-initial", "--write-scene",
        tmp_path / "cli_scene.json")
    r = carom.compare(str(THREE_CUSHION), str(MEASURED), fit_initial=True, report=tmp_path / "py")
    assert untimed(r) == untimed(load_json(tmp_path / "cli" / "report.json"))
    assert r == load_json(tmp_path / "py" / "report.json")
    assert (tmp_path / "py" / "report.md").exists()
    if carom.HAVE_RENDER:
        assert "paths.png" in r["figures"] and (tmp_path / "py" / "paths.png").exists()
    # the fitted scene, as --write-scene writes it
    assert r.scene.to_dict() == load_json(tmp_path / "cli_scene.json")
    # without a folder: the same numbers, no figures
    bare = carom.compare(three_cushion, carom.read_measurement(MEASURED), fit_initial=True)
    assert bare["figures"] == [] and bare["rmse_m"] == r["rmse_m"]
    assert r["rmse_m"] > 0.05  # the hidden rail law sends the baseline astray


def test_compare_errors_name_the_key(three_cushion, tmp_path):
    rest = three_cushion.replace(shot=None)
    with pytest.raises(ValueError, match=r"no \"shot\" and no moving ball"):
        carom.compare(rest, MEASURED)
    with pytest.raises(ValueError, match=r"^ball: no ball \"blue\""):
        carom.compare(three_cushion, MEASURED, ball="blue")
    bad = tmp_path / "m.csv"
    bad.write_text("t,ball,x,y\n0,green,0.5,0.5\n")
    with pytest.raises(ValueError, match=r"green"):
        carom.compare(three_cushion, bad)


def test_diagnose_finds_the_hidden_rail_law_and_the_verdict_lowers_the_error(cli, tmp_path, three_cushion):
    measured = carom.synth(three_cushion, {"rail_constant": {"e": 0.75}}, noise=0.001, fps=60, seed=1)
    measured.to_csv(tmp_path / "m.csv")
    d = carom.diagnose(three_cushion, tmp_path / "m.csv", only=["rail_constant", "mathavan2010"], rungs=1,
                       report=tmp_path / "py")
    assert d["verdict"] == "most likely missing: rail_constant"
    assert d == load_json(tmp_path / "py" / "report.json")
    cli("diagnose", THREE_CUSHION, tmp_path / "m.csv", "--only", "rail_constant,mathavan2010", "--rungs", 1,
        "--report", tmp_path / "cli", "-q")
    cli_json = load_json(tmp_path / "cli" / "report.json")
    assert untimed(d) == untimed(cli_json)
    # applying the verdict: the fitted e on the scene, and the error falls
    last = d["ladder"][-1]
    assert last["laws"] == ["rail_constant"]
    e = last["params"]["e"]
    fitted = three_cushion.with_fitted(last)
    assert fitted.laws[0]["name"] == "rail_constant" and fitted.laws[0]["params"]["e"] == e
    assert three_cushion.with_fitted(last["params"], laws=last["laws"]) == fitted
    before = carom.compare(three_cushion, measured, fit_initial=True)["rmse_m"]
    after = carom.compare(fitted, measured, fit_initial=True)["rmse_m"]
    assert after < before / 10 and abs(e - 0.75) < 0.02


def test_fit_equals_the_cli(cli, tmp_path, three_cushion):
    measured = carom.synth(three_cushion, {"mu_cloth": 0.08}, noise=0.0005, fps=60, seed=4)
    measured.to_csv(tmp_path / "m.csv")
    r = carom.fit(three_cushion, tmp_path / "m.csv", params=["mu_cloth"], jobs=1, out=tmp_path / "py")
    cli("fit", THREE_CUSHION, tmp_path / "m.csv", "--params", "mu_cloth", "--jobs", 1, "--out", tmp_path / "cli",
        "-q")
    cli_json = load_json(tmp_path / "cli" / "fit.json")
    assert untimed(r) == untimed(cli_json)
    assert r["params"]["mu_cloth"]["value"] == pytest.approx(0.08, abs=0.002)
    assert load_json(tmp_path / "py" / "fit.json") == dict(r)


def test_empirical_equals_the_cli(cli, tmp_path, three_cushion):
    measured = carom.synth(three_cushion, {"rail_constant": {"e": 0.8}}, noise=0.0005, fps=120, seed=5)
    measured.to_csv(tmp_path / "m.csv")
    r = carom.empirical(three_cushion, tmp_path / "m.csv", fit=True, out=tmp_path / "py")
    cli("empirical", THREE_CUSHION, tmp_path / "m.csv", "--fit", "--out", tmp_path / "cli")
    for name, key in (("summary.json", "summary"), ("physics.json", "physics")):
        assert untimed(r[key]) == untimed(load_json(tmp_path / "cli" / name))
        assert r[key] == load_json(tmp_path / "py" / name)
    assert sorted(r["figures"]) == sorted(p.name for p in (tmp_path / "cli").iterdir()
                                          if p.suffix in (".png", ".svg"))


def test_laws_registry_and_applying_a_law(cli, tmp_path):
    names = [l["name"] for l in carom.laws()]
    listing = cli("law", "--list").stdout
    for n in names:
        assert f"{n} (" in listing
    assert "han2005" in names and "rail_constant" in names
    states = {"cushion": ["right", "top", "left"], "vx": [1.0, 0.3, -2.0], "vy": [0.2, 1.5, 0.1],
              "wz": [0.0, 10.0, -5.0]}
    out = carom.apply_law("han2005", states)
    path = tmp_path / "in.csv"
    with open(path, "w") as f:
        f.write("cushion,vx,vy,wx,wy,wz\n")
        for k in range(3):
            f.write(f"{states['cushion'][k]},{states['vx'][k]!r},{states['vy'][k]!r},0,0,{states['wz'][k]!r}\n")
    cli("law", "han2005", "--states", path, "--out", tmp_path / "out.csv")
    rows = list(csv.DictReader(io.StringIO((tmp_path / "out.csv").read_text())))
    for k, row in enumerate(rows):
        for c in ("vx", "vy", "wx", "wy", "wz"):
            assert float(row[c]) == out[c][k]
    assert out["vx"][0] < 0  # a ball hitting the right cushion comes back
    ball = carom.apply_law("han2005_ball", {"vx1": 1.0, "x1": 0.5, "y1": 0.5, "x2": 0.5 + 2 * 0.03275, "y2": 0.5})
    assert ball["vx2"] == pytest.approx(0.99) and ball["vx1"] == pytest.approx(0.01)
    with pytest.raises(ValueError, match=r"unknown cushion"):
        carom.apply_law("han2005", {"cushion": "north", "vx": 1.0})
    with pytest.raises(ValueError, match=r"han200"):
        carom.apply_law("han200", {"cushion": "top", "vy": 1.0})


@pytest.mark.skipif(not (REAL3C / "shots").is_dir(), reason="the real shots (../shared/data/real3c) are absent")
def test_a_real_shot_compares():
    shot = sorted((REAL3C / "shots").iterdir())[0]
    scene = carom.Scene.load(shot / "scene.json")
    m = carom.read_measurement(shot / "measured.csv", table=scene)
    r = carom.compare(scene, m, fit_initial=True)
    assert np.isfinite(r["rmse_m"]) and r["rmse_m"] < 1.0
    assert r.scene is not None and carom.simulate(r.scene).rest_time > 0


@pytest.fixture(scope="module")
def dataset(tmp_path_factory, three_cushion):
    """Two synthetic shots with a higher cloth friction hidden, laid out as DIR/shots/NNN/."""
    root = tmp_path_factory.mktemp("dataset")
    for k, (speed, aim) in enumerate(((2.2, 330.0), (2.6, 20.0)), start=1):
        shot = root / "shots" / f"{k:03d}"
        shot.mkdir(parents=True)
        sc = three_cushion.with_shot(speed=speed, aim_deg=aim)
        sc.save(shot / "scene.json")
        carom.synth(sc, {"mu_cloth": 0.09}, noise=0.0005, fps=50, seed=k, out=shot / "measured.csv")
    return root


def test_dataset_fit_equals_the_cli(cli, tmp_path, dataset):
    r = carom.fit(dataset=dataset, params="mu_cloth", jobs=2, starts=1)
    cli("fit", "--dataset", dataset, "--params", "mu_cloth", "--jobs", 2, "--starts", 1, "--out", tmp_path / "cli", "-q")
    assert untimed(r) == untimed(load_json(tmp_path / "cli" / "fit.json"))
    assert set(r["shots"]) == {"001", "002"}
    assert r["params"]["mu_cloth"]["value"] == pytest.approx(0.09, abs=0.003)
    # the same shots given as pairs: the same fit
    pairs = [(dataset / "shots" / n / "scene.json", dataset / "shots" / n / "measured.csv") for n in ("001", "002")]
    assert untimed(carom.fit(shots=pairs, params=["mu_cloth"], jobs=1, starts=1)) == untimed(r)


def test_dataset_diagnosis_names_the_hidden_friction(tmp_path, dataset):
    d = carom.diagnose(dataset=dataset, only=["mu_cloth", "rail_constant"], rungs=1, folds=2, jobs=2,
                       report=tmp_path / "r")
    assert d["verdict"] == "most likely missing: mu_cloth"
    assert d == load_json(tmp_path / "r" / "report.json")
    assert (tmp_path / "r" / "fit.json").exists() and (tmp_path / "r" / "report.md").exists()
    with pytest.raises(ValueError, match=r"^folds: 3 folds for 2 shots"):
        carom.diagnose(dataset=dataset, folds=3)
