"""Scenes: a table, balls, a cue strike, physics and frames (docs/conventions.md section 6)."""
from __future__ import annotations

import copy
import json
import os
from typing import Any, Mapping, NamedTuple, Sequence

from . import _carom

PHASES = tuple(_carom.phase_names())  # phase codes 0..3: sliding, rolling, spinning, stationary


class BallState(NamedTuple):
    """One ball's state: position x, y (m), velocity vx, vy (m/s), angular velocity wx, wy, wz
    (rad/s, table frame) and motion phase ("sliding", "rolling", "spinning", "stationary")."""

    x: float
    y: float
    vx: float
    vy: float
    wx: float
    wy: float
    wz: float
    phase: str


def states_from_array(ids, a) -> dict[str, BallState]:
    """{ball id: BallState} from the compiled part's (balls, 8) state array."""
    return {i: BallState(*(float(v) for v in row[:7]), PHASES[int(row[7])]) for i, row in zip(ids, a)}


class Scene:
    """A shot set up on a table, exactly what a scene file holds.

    Build one from a file (``Scene.load(path)``), a dict in the scene file's layout
    (``Scene({...})``) or keyword arguments, one per section of the file::

        Scene(table={"preset": "han2005"},
              balls=[{"id": "white", "pos": [0.6, 0.4]}, {"id": "red", "pos": [0.95, 0.32]}],
              shot={"ball": "white", "speed": 2.0, "aim_deg": 30, "cue_point": "C"})

    Units are SI (m, s, kg, rad, m/s, rad/s; ``aim_deg`` and ``elevation_deg`` in degrees).
    Every scene is checked by the same reader as ``carom simulate``: bad input raises
    ``ValueError`` with one line naming the source and the key path, e.g.
    ``<dict>: balls[1].pos: ball "red" overlaps ...``.

    A Scene does not change: ``with_params``, ``with_law``, ``without_law``, ``with_shot``,
    ``with_frames`` and ``replace`` return new, checked scenes. ``to_dict``, ``to_json`` and
    ``save`` write it back in the file's layout.
    """

    __slots__ = ("_data", "_handle")

    def __init__(self, data: Mapping[str, Any] | None = None, /, **sections: Any) -> None:
        d = copy.deepcopy(dict(data)) if data is not None else {}
        d.update(copy.deepcopy(sections))
        self._set(d, "<dict>")

    def _set(self, data: dict, source: str, handle=None) -> None:
        self._data = data
        self._handle = handle if handle is not None else _carom.parse_scene(json.dumps(data), source)

    @classmethod
    def _from(cls, data: dict, handle) -> "Scene":
        s = cls.__new__(cls)
        s._data = data
        s._handle = handle
        return s

    # ---- reading and writing ----
    @classmethod
    def load(cls, path: str | os.PathLike) -> "Scene":
        """Reads a scene file (JSON). Errors name the file and the key, as the CLI's do."""
        path = os.fspath(path)
        h = _carom.load_scene(path)
        return cls._from(json.loads(h.text), h)

    @classmethod
    def from_json(cls, text: str, source: str = "<string>") -> "Scene":
        """Parses a scene from JSON text; `source` names it in error messages."""
        h = _carom.parse_scene(text, source)
        return cls._from(json.loads(text), h)

    def to_dict(self) -> dict:
        """The scene in the file's layout (a deep copy: changing it changes nothing here)."""
        return copy.deepcopy(self._data)

    def to_json(self, indent: int | None = 2) -> str:
        """The scene as JSON text, as ``save`` writes it."""
        return json.dumps(self._data, indent=indent) + ("\n" if indent is not None else "")

    def save(self, path: str | os.PathLike) -> None:
        """Writes the scene file (JSON); ``Scene.load`` reads it back to the same scene."""
        path = os.fspath(path)
        tmp = f"{path}.tmp-{os.getpid()}"
        with open(tmp, "w") as f:
            f.write(self.to_json())
        os.replace(tmp, path)

    # ---- changed copies ----
    def _derived(self, d: dict) -> "Scene":
        return Scene._from(d, _carom.parse_scene(json.dumps(d), self.source))

    def replace(self, **sections: Any) -> "Scene":
        """A copy with whole sections replaced (table, balls, shot, physics, frames; None removes one)."""
        d = self.to_dict()
        for k, v in sections.items():
            if v is None:
                d.pop(k, None)
            else:
                d[k] = copy.deepcopy(v)
        return self._derived(d)

    def with_params(self, **params: float | None) -> "Scene":
        """A copy with baseline physics parameters set (``physics.params``): mu_cloth, M_z, M_R,
        e_ball, eps (m), g (m/s^2), e_rail, mu_rail, cue_mass (kg), e_tip. ``None`` removes a
        value (back to the preset's, or to Han's Eq. 26/27 for e_rail / mu_rail)."""
        d = self.to_dict()
        p = d.setdefault("physics", {}).setdefault("params", {})
        for k, v in params.items():
            if v is None:
                p.pop(k, None)
            else:
                p[k] = float(v)
        return self._derived(d)

    def with_law(self, name: str, **params: float) -> "Scene":
        """A copy with a registered law turned on (``physics.effects``; see ``carom.laws()``),
        its parameters set from the keywords (the others keep their defaults). A law already
        on keeps its place and gets the new values."""
        d = self.to_dict()
        effects = d.setdefault("physics", {}).setdefault("effects", [])
        for e in effects:
            if e.get("name") == name:
                e.setdefault("params", {}).update({k: float(v) for k, v in params.items()})
                break
        else:
            effects.append({"name": name, "params": {k: float(v) for k, v in params.items()}})
        return self._derived(d)

    def without_law(self, name: str) -> "Scene":
        """A copy with the law `name` turned off."""
        d = self.to_dict()
        effects = d.get("physics", {}).get("effects", [])
        kept = [e for e in effects if e.get("name") != name]
        if len(kept) == len(effects):
            raise ValueError(f"{self.source}: physics.effects: no law \"{name}\" is on")
        d["physics"]["effects"] = kept
        return self._derived(d)

    def with_fitted(self, fitted: Mapping[str, Any], laws: Sequence[str] = ()) -> "Scene":
        """A copy with fitted values set: a rung of a diagnosis (``d["ladder"][-1]``: its
        ``laws`` turned on, its ``params`` set), or a ``params`` mapping ({"mu_cloth": 0.08,
        "rail_constant.e": 0.75}, or fit.json's {name: {"value": ...}}) with the `laws` to
        turn on first. ``law.param`` turns that law on; a bare name sets a baseline parameter,
        else the parameter of that name of the one law on that has it."""
        if "params" in fitted and isinstance(fitted.get("params"), Mapping):
            laws = list(laws) + list(fitted.get("laws", []))
            fitted = fitted["params"]
        scene = self
        on = {l["name"] for l in scene.laws}
        for law in laws:
            if law not in on:
                scene = scene.with_law(law)
                on.add(law)
        baseline = set(self.params)
        for name, v in fitted.items():
            value = v["value"] if isinstance(v, Mapping) else v
            if value is None:
                continue
            if "." in name:
                law, p = name.split(".", 1)
                scene = scene.with_law(law, **{p: value})
            elif name in baseline:
                scene = scene.with_params(**{name: value})
            else:
                owners = [l["name"] for l in scene.laws if name in l["params"]]
                if len(owners) != 1:
                    which = "no law on has it" if not owners else "laws " + ", ".join(owners) + " have it"
                    raise ValueError(f"{self.source}: {name}: not a baseline parameter and {which} "
                                     f"(write law.{name})")
                scene = scene.with_law(owners[0], **{name: value})
        return scene

    def with_shot(self, **shot: Any) -> "Scene":
        """A copy with the cue strike's keys set (ball, speed | cue_speed | impulse | stroke_force,
        aim_deg, cue_point | side + height, stroke, elevation_deg). The strength and the tip
        position replace any given before."""
        d = self.to_dict()
        s = d.setdefault("shot", {})
        strength = {"speed", "cue_speed", "impulse", "stroke_force"}
        if strength & shot.keys():
            for k in strength:
                s.pop(k, None)
        if {"cue_point"} & shot.keys():
            s.pop("side", None)
            s.pop("height", None)
        if {"side", "height"} & shot.keys():
            s.pop("cue_point", None)
        s.update(shot)
        return self._derived(d)

    def with_frames(self, fps: float | None = None, until: float | str | None = None) -> "Scene":
        """A copy with the frame rate (1/s) or the end of the frames (s, or "rest") set."""
        d = self.to_dict()
        f = d.setdefault("frames", {})
        if fps is not None:
            f["fps"] = fps
        if until is not None:
            f["until"] = until
        return self._derived(d)

    # ---- what the reader made of it ----
    @property
    def source(self) -> str:
        """The file the scene was read from ("<dict>" or "<string>" otherwise)."""
        return self._handle.source

    @property
    def ball_ids(self) -> list[str]:
        return list(self._handle.ids)

    @property
    def cue_ball(self) -> str:
        """The struck ball (or the first moving one)."""
        return self._handle.cue_ball

    @property
    def has_shot(self) -> bool:
        return self._handle.has_strike

    @property
    def table(self) -> dict:
        """preset, length and width (m, at the cushion noses), ball_radius (m), ball_mass (kg)."""
        return self._handle.table

    @property
    def physics_preset(self) -> str:
        return self._handle.physics_preset

    @property
    def params(self) -> dict[str, float]:
        """Every baseline parameter's value in this scene (NaN e_rail / mu_rail: Han's Eq. 26 / 27)."""
        return self._handle.params

    @property
    def laws(self) -> list[dict]:
        """The laws turned on: name, law, kind and params ({name: value})."""
        return self._handle.laws

    @property
    def fps(self) -> float:
        """frames.fps, 1/s."""
        return self._handle.fps

    @property
    def until(self) -> float | None:
        """frames.until in s, or None for "rest"."""
        u = self._handle.until
        return None if u < 0 else u

    def initial_state(self) -> dict[str, BallState]:
        """Every ball before the strike."""
        return states_from_array(self._handle.ids, self._handle.initial_state())

    def struck_state(self) -> dict[str, BallState]:
        """Every ball right after the strike (the state the simulation starts from)."""
        return states_from_array(self._handle.ids, self._handle.struck_state())

    def simulate(self, fps: float | None = None, until: float | None = None):
        """``carom.simulate(self, fps, until)``."""
        from .simulation import simulate

        return simulate(self, fps=fps, until=until)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scene) and self._data == other._data

    def __repr__(self) -> str:
        shot = self._data.get("shot")
        what = f", shot by {self.cue_ball}" if shot else ""
        return (f"Scene({self.source!r}: {self.table['preset']} table, {len(self.ball_ids)} balls "
                f"{', '.join(self.ball_ids)}{what}, {self.physics_preset} physics"
                f"{', laws ' + ', '.join(l['name'] for l in self.laws) if self.laws else ''})")


def load_scene(path: str | os.PathLike) -> Scene:
    """Reads a scene file: ``Scene.load(path)``."""
    return Scene.load(path)


def as_scene(scene: "Scene | str | os.PathLike | Mapping") -> Scene:
    """A Scene from a Scene, a scene file's path or a dict in the file's layout."""
    if isinstance(scene, Scene):
        return scene
    if isinstance(scene, Mapping):
        return Scene(scene)
    return Scene.load(scene)

