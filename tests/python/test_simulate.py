"""Simulations from Python hold the same numbers as the CLI's CSV and JSON files."""
import csv
import io
import json
import threading
import time

import numpy as np
import pytest

import carom
from conftest import SCENES, THREE_CUSHION, load_json

BUNDLED = sorted(SCENES.glob("*.json"))


def cli_rows(text):
    return list(csv.DictReader(io.StringIO(text)))


def g10(v):
    return "%.10g" % v  # the CLI's fmtSig(x, 10)


def assert_matches_csv(sim, csv_text):
    rows = cli_rows(csv_text)
    ids = sim.ball_ids
    n = len(sim.t)
    assert len(rows) == n * len(ids)
    for k, row in enumerate(rows):
        frame, ball = divmod(k, len(ids))
        tr = sim[ids[ball]]
        assert row["ball"] == ids[ball]
        for col in ("t", "x", "y", "vx", "vy", "wx", "wy", "wz"):
            assert g10(getattr(tr, col)[frame]) == row[col], (k, col)
        assert tr.phase[frame] == row["phase"]


@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: p.stem)
def test_trajectory_equals_cli_csv_to_the_last_digit(cli, tmp_path, path):
    cli("simulate", path, "--fps", 120, "--out", tmp_path / "t.csv", "--events", tmp_path / "e.csv",
        "--json", tmp_path / "s.json")
    sim = carom.simulate(path, fps=120)
    assert_matches_csv(sim, (tmp_path / "t.csv").read_text())
    # the events CSV and the structured array hold the same events
    ev = cli_rows((tmp_path / "e.csv").read_text())
    assert len(ev) == len(sim.events)
    for row, e in zip(ev, sim.events):
        assert (row["type"], row["ball"], row["other"]) == (e["type"], e["ball"], e["other"])
        assert row["t"] == g10(e["t"]) and row["x"] == g10(e["x"]) and row["y"] == g10(e["y"])
        assert row["diamond"] == ("" if np.isnan(e["diamond"]) else g10(e["diamond"]))
    assert sim.events_csv() == (tmp_path / "e.csv").read_text()
    summary = load_json(tmp_path / "s.json")
    assert sim.summary() == summary


def test_scene_fps_and_csv_text(cli, tmp_path, three_cushion):
    # without fps the scene's frames.fps (600) is used, as the CLI does
    cli("simulate", THREE_CUSHION, "--out", tmp_path / "t.csv")
    sim = carom.simulate(three_cushion)
    assert sim.fps == 600
    assert sim.to_csv() == (tmp_path / "t.csv").read_text()
    assert_matches_csv(sim, (tmp_path / "t.csv").read_text())


def test_an_unseen_scene_built_from_a_dict(cli, tmp_path):
    rng = np.random.default_rng(7)
    scene = carom.Scene(
        table={"preset": "match"},
        balls=[{"id": "white", "pos": [0.4, 0.3]}, {"id": "yellow", "pos": [2.1, 1.05]},
               {"id": "red", "pos": [1.3, 0.7]}],
        shot={"ball": "white", "speed": float(rng.uniform(1.5, 3.5)), "aim_deg": float(rng.uniform(0, 360)),
              "side": 0.3, "height": -0.2},
        physics={"effects": [{"name": "table_slope", "params": {"slope_x": 2e-4}}]},
        frames={"fps": 50, "until": 3.0})
    scene.save(tmp_path / "unseen.json")
    cli("simulate", tmp_path / "unseen.json", "--out", tmp_path / "t.csv", "--events", tmp_path / "e.csv")
    sim = carom.simulate(scene)
    assert_matches_csv(sim, (tmp_path / "t.csv").read_text())
    assert sim.events_csv() == (tmp_path / "e.csv").read_text()


def test_state_at_is_exact_at_frames_and_between(three_cushion):
    sim = carom.simulate(three_cushion, fps=100)
    k = 37
    s = sim.state_at(sim.t[k])
    w = sim["white"]
    assert s["white"].x == w.x[k] and s["white"].vy == w.vy[k] and s["white"].phase == w.phase[k]
    times = np.linspace(0.0, sim.rest_time, 57)
    many = sim.state_at(times)
    assert set(many) == set(sim.ball_ids)
    for i in (0, 20, 56):
        one = sim.state_at(times[i])
        for b in sim.ball_ids:
            assert many[b].x[i] == one[b].x and many[b].wz[i] == one[b].wz
    rest = sim.final_state()
    assert all(b.phase == "stationary" for b in rest.values())
    assert sim.state_at(sim.rest_time + 1.0)["red"].x == rest["red"].x


def test_events_structured_array(three_cushion):
    ev = carom.simulate(three_cushion).events
    assert ev.dtype == carom.EVENT_DTYPE
    assert ev["type"][0] == "strike" and ev["ball"][0] == "white"
    cushion = ev[ev["type"] == "ball_cushion"]
    assert len(cushion) > 3 and set(cushion["other"]) <= {"bottom", "right", "top", "left"}
    assert np.all(np.diff(ev["t"]) >= 0)
    assert np.all(np.isfinite(cushion["diamond"])) and np.all(cushion["speed"] > 0)


def _same(a, b):
    assert a.ball_ids == b.ball_ids and a.rest_time == b.rest_time
    for f in carom.EVENT_DTYPE.names:
        assert np.array_equal(a.events[f], b.events[f], equal_nan=a.events[f].dtype.kind == "f")
    for ball in a.ball_ids:
        assert np.array_equal(a[ball].array(), b[ball].array())
        assert np.array_equal(a[ball].phase_code, b[ball].phase_code)


def test_simulate_many_on_threads_equals_one_by_one():
    scenes = [carom.Scene.load(p) for p in BUNDLED]
    varied = [scenes[2].with_shot(speed=1.0 + 0.25 * k, aim_deg=10.0 * k) for k in range(12)]
    allsc = scenes + varied
    one = [carom.simulate(s) for s in allsc]
    for jobs in (1, 2, 4):
        many = carom.simulate_many(allsc, jobs=jobs)
        assert len(many) == len(allsc)
        for a, b in zip(one, many):
            _same(a, b)


def test_python_threads_share_the_module(three_cushion):
    # simulate releases the GIL: Python threads run shots at the same time, same results
    ref = carom.simulate(three_cushion)
    out = [None] * 4

    def work(i):
        out[i] = carom.simulate_many([three_cushion] * 20, jobs=1)[-1]

    ts = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    for sim in out:
        _same(ref, sim)


def test_the_gil_is_released_while_shots_run(three_cushion):
    # this thread keeps running Python while another thread's simulate_many works: no pause in
    # its loop comes near the length of the batch (a call holding the GIL pauses it throughout;
    # checked with re.match's backtracking, which holds it: the longest pause equals the call)
    done, span = threading.Event(), []

    def work():
        t0 = time.perf_counter()
        carom.simulate_many([three_cushion] * 5000, jobs=1)
        span.append(time.perf_counter() - t0)
        done.set()

    t = threading.Thread(target=work)
    last, gap = time.perf_counter(), 0.0
    t.start()
    while not done.is_set():
        now = time.perf_counter()
        gap, last = max(gap, now - last), now
    t.join()
    assert span[0] > 0.05 and gap < span[0] / 2, (gap, span[0])


def test_general_evolver_with_a_motion_law(three_cushion):
    flat = carom.simulate(three_cushion)
    sloped = carom.simulate(three_cushion.with_law("table_slope", slope_y=0.002))
    assert sloped.rest_time != flat.rest_time
    assert abs(sloped.final_state()["white"].y - flat.final_state()["white"].y) > 1e-3


def test_frame_budget_is_refused_naming_fps(three_cushion):
    with pytest.raises(ValueError, match=r"^fps: .*trajectory rows"):
        carom.simulate(three_cushion, fps=1e6).balls


def test_simulate_many_is_a_sequence(three_cushion):
    sims = carom.simulate_many([three_cushion, three_cushion.with_shot(speed=1.0)], fps=50, jobs=1)
    assert len(sims) == 2 and isinstance(sims, carom.Simulations)
    assert sims[-1] is sims[1] and sims[0].fps == 50
    assert [s.rest_time for s in sims] == [s.rest_time for s in sims[:]]
    assert sims[1].rest_time < sims[0].rest_time
    with pytest.raises(IndexError):
        sims[2]
    with pytest.raises(ValueError, match=r"balls\"? .*overlap|overlap"):
        carom.simulate_many([{"balls": [{"id": "a", "pos": [0.5, 0.5]}, {"id": "b", "pos": [0.5, 0.5]}]}])
