"""Model versus measurement: compare, fit, diagnose, empirical and synth, as the CLI runs them.

Each returns what the command writes as its report file (report.json, fit.json, summary.json)
as Python objects; given a folder (``report=`` / ``out=``) it writes the command's files there
too, figures included, and the object equals the file.
"""
from __future__ import annotations

import json
import os
import warnings
from typing import Iterable, Mapping, Sequence

from . import _carom
from .measurement import Measurement, as_measurement
from .scene import Scene, as_scene


class CaromWarning(UserWarning):
    """A measurement that looks implausible for its scene (the CLI's "carom: warning: ...")."""


class Report(dict):
    """A report file's content (a dict), with what the CLI prints besides:

    - ``scene``: compare only: the scene with the strike compared (the fitted one with
      fit_initial=True) and the physics held, as ``--write-scene`` writes it (or None);
    - ``warnings``: plausibility warnings (also issued as CaromWarning);
    - ``notes``: what was repaired in the measurement.
    """

    scene: Scene | None = None
    warnings: list
    notes: list

    def __init__(self, content: dict, scene: Scene | None = None, warnings_: Sequence[str] = (),
                 notes: Sequence[str] = ()) -> None:
        super().__init__(content)
        self.scene = scene
        self.warnings = list(warnings_)
        self.notes = list(notes)


def _warn(ws: Iterable[str]) -> list:
    ws = list(ws)
    for w in ws:
        warnings.warn(w, CaromWarning, stacklevel=3)
    return ws


def _path(p) -> str:
    return "" if p is None else os.fspath(p)


def _shots(scene, measured, shots, read) -> list:
    if shots is None:
        if scene is None or measured is None:
            raise ValueError("give a scene and a measurement, shots=[(scene, measurement), ...] or dataset=DIR")
        shots = [(scene, measured)]
    out = []
    for k, item in enumerate(shots):
        sc = as_scene(item[0])
        m = as_measurement(item[1], sc, **read)
        # named as the CLI names a shot: its scene's folder, else the file's stem
        name = os.path.basename(os.path.dirname(sc.source)) or os.path.splitext(os.path.basename(sc.source))[0]
        if sc.source.startswith("<") or name == ".":
            name = f"shot{k + 1:03d}"
        out.append((sc._handle, m._h, name))
    return out


def compare(scene: Scene | str | os.PathLike | dict, measured: Measurement | str | os.PathLike, *,
            fit_initial: bool = False, fit_elevation: bool = False, fit_window: float = -1.0,
            time_offset: float | None = None, ball: str | None = None,
            physics: str | os.PathLike | None = None, report: str | os.PathLike | None = None,
            rename: Mapping[str, str] | None = None, mirror_y: bool = False, format: str = "auto",
            corners: Sequence[float] | None = None, shot: str | None = None) -> Report:
    """Holds a scene against measured tracks (``carom compare``) and returns report.json as a dict:
    rmse_m, noise_floor_m, per-ball errors, matched events, first divergence, fitted initial state.

    fit_initial: estimate the strike (speed, direction, spin, strike time) from the data;
    fit_elevation: free the cue elevation too; fit_window: seconds of data after the strike to
    fit (-1 whole measurement, 0 through the struck ball's 3rd event); time_offset:
    measurement time of the strike (s; default estimated); ball: the struck ball; physics: a
    fit.json whose parameters are set first; report: folder for report.md, report.json and the
    figures paths.png, error.png; rename: {name in file: ball id}; mirror_y: y -> W - y.
    format / corners / shot: how to read `measured` when it is a path.

    ``result.scene`` is the scene with the compared strike (for simulate, diagram, compare again).
    """
    sc = as_scene(scene)
    m = as_measurement(measured, sc, format=format, corners=corners, shot=shot)
    r = _carom.compare(sc._handle, m._h, bool(fit_initial), bool(fit_elevation), float(fit_window),
                       None if time_offset is None else float(time_offset), ball or "", _path(physics),
                       _path(report), dict(rename or {}), bool(mirror_y))
    fitted = None
    if r["scene"] is not None:
        fitted = Scene._from(r["scene"], _carom.parse_scene(json.dumps(r["scene"]), sc.source))
    return Report(r["report"], fitted, _warn(r["warnings"]), r["notes"])


def fit(scene=None, measured=None, *, shots: Sequence[tuple] | None = None, dataset: str | os.PathLike | None = None,
        params: Sequence[str] | str | None = None, initial: bool = False, elevation: bool = False,
        physics: str | os.PathLike | None = None, starts: int = 3, jobs: int | None = None, limit: int = 0,
        only: Sequence[str] | None = None, out: str | os.PathLike | None = None) -> Report:
    """Fits physics parameters to one shot, several (shots=[(scene, measured), ...]) or a dataset
    folder (DIR/shots/NNN/{scene.json,measured.csv}) as ``carom fit`` does; returns fit.json:
    params (value, stderr, unit, bounds, status), correlations, rmse_m and per shot the fitted
    strike and errors.

    params: free parameters (baseline names, ``law.param``, a law name; default: mu_cloth, M_R,
    M_z, e_ball and the parameters of the laws on; [] or "none": initial states only);
    initial: fit the strike of a single shot too (always with several); elevation: the cue
    elevation too; physics: an earlier fit.json whose values are held; starts: global-search
    starts; jobs: threads (same result for any); limit / only: dataset shots; out: folder for
    fit.json."""
    if isinstance(params, str):
        params = [] if params == "none" else [p for p in params.split(",") if p]
    cases = [] if dataset is not None else _shots(scene, measured, shots, {})
    r = _carom.fit(cases, _path(dataset), int(limit), list(only or []), None if params is None else list(params),
                   bool(initial), bool(elevation), _path(physics), int(starts), 0 if jobs is None else int(jobs),
                   _path(out))
    return Report(r["fit"], None, _warn(r["warnings"]))


def diagnose(scene=None, measured=None, *, dataset: str | os.PathLike | None = None,
             only: Sequence[str] | None = None, rungs: int = 3, elevation: bool = False,
             report: str | os.PathLike | None = None, folds: int = 2, jobs: int | None = None, limit: int = 0,
             shots: Sequence[str] | None = None, outer_folds: int | None = None) -> Report:
    """Finds which physical effect the model is missing (``carom diagnose``); returns report.json:
    verdict ("most likely missing: A[+B]", "no missing effect", "no candidate explains the
    error (...)" or, when a set passed but leaves more than 3 noise floors, "no candidate explains
    the error (...); best partial set A+B explains S % of it", with partial_set and
    explained_share), sentence, ranking, ladder (each rung's laws and fitted parameters),
    localization, local_effects and every number.

    One shot: scene and measured. A dataset: dataset=DIR (physics shared by the shots; `folds`
    choice folds for the held-out gate (``--choice-folds``); `outer_folds` outer folds of the
    nested validation that scores shots held out (``--folds``; None: 5, at most half the shots;
    0: none); limit / shots pick shots; jobs threads). only: candidates to
    try; rungs: most candidates the ladder adds; elevation: fit the cue elevation too;
    report: folder for report.md, report.json, the ladder figure and the rungs' comparisons."""
    if dataset is not None:
        return Report(_carom.diagnose_dataset(_path(dataset), int(limit), list(shots or []), int(folds), int(rungs),
                                              0 if jobs is None else int(jobs), list(only or []), bool(elevation),
                                              _path(report), -1 if outer_folds is None else int(outer_folds)))
    if scene is None or measured is None:
        raise ValueError("diagnose needs a scene and a measurement, or dataset=DIR")
    sc = as_scene(scene)
    m = as_measurement(measured, sc)
    return Report(_carom.diagnose(sc._handle, m._h, list(only or []), int(rungs), bool(elevation), _path(report)))


def empirical(scene=None, measured=None, *, shots: Sequence[tuple] | None = None,
              dataset: str | os.PathLike | None = None, fit: bool = False, fit_strike: bool = False,
              limit: int = 0, only: Sequence[str] | None = None, out: str | os.PathLike | None = None) -> dict:
    """Measures rebounds, throw, deceleration and the residual force field from the tracks
    (``carom empirical``). Returns {"summary": summary.json, "physics": physics.json (with
    fit=True: e(v_n), mu(theta), mu_ball fitted; else None), "figures": names written}.
    out: folder for impacts.csv, motion_field.csv, summary.json, physics.json and the figures."""
    cases = [] if dataset is not None else _shots(scene, measured, shots, {})
    return _carom.empirical(cases, _path(dataset), int(limit), list(only or []), bool(fit), bool(fit_strike),
                            _path(out))


def _effect_specs(effects) -> list[str]:
    if isinstance(effects, Mapping):
        specs = []
        for name, v in effects.items():
            if isinstance(v, Mapping):
                specs.append(name + (":" + ",".join(f"{k}={float(x)!r}" for k, x in v.items()) if v else ""))
            else:
                specs.append(f"{name}={float(v)!r}")
        return specs
    if isinstance(effects, str):
        return [effects]
    return list(effects)


def synth(scene: Scene | str | os.PathLike | dict, effects: Mapping | Sequence[str] | str = (), *,
          noise: float = 0.0, fps: float = 120.0, drop: float = 0.0, seed: int = 1, t0: float = 0.0,
          before: float = 0.0, after: float = 0.3, round: float = 0.0, min_move: float = 0.0,
          out: str | os.PathLike | None = None) -> Measurement:
    """A synthetic measurement (``carom synth``): the scene simulated with hidden effects, seen
    through a tracker.

    effects: {"rail_constant": {"e": 0.75}, "e_ball": 0.85} (a law with parameters, or a
    baseline parameter), or the CLI's strings ["rail_constant:e=0.75", "e_ball=0.85"].
    noise: RMS of the 2-D position error (m); fps: frame rate (1/s); drop: probability of a
    missing ball in a frame; seed; t0: measurement time of the strike (s); before / after:
    seconds of frames before the strike and after rest; round: grid positions are rounded to
    (m); min_move: a row kept only when the ball moved this far (m). out: write carom's CSV."""
    sc = as_scene(scene)
    m = Measurement(_carom.synth(sc._handle, _effect_specs(effects), float(noise), float(fps), float(drop), int(seed),
                                 float(t0), float(before), float(after), float(round), float(min_move)))
    if out is not None:
        m.to_csv(out)
    return m


__all__ = ["compare", "fit", "diagnose", "empirical", "synth", "Report", "CaromWarning"]
