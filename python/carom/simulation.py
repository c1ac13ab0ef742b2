"""Simulated shots as numpy arrays: trajectories, events, states at any time, pictures."""
from __future__ import annotations

import os
from typing import Iterable, Sequence
from collections.abc import Sequence as _SequenceABC

import numpy as np

from . import _carom
from .scene import PHASES, BallState, Scene, as_scene, states_from_array

EVENT_DTYPE = np.dtype([("t", "f8"), ("type", "U13"), ("ball", "U16"), ("other", "U16"), ("x", "f8"),
                        ("y", "f8"), ("diamond", "f8"), ("speed", "f8")])


class Trajectory:
    """One ball sampled at a fixed frame rate: numpy arrays of equal length.

    t (s, shot time: the strike at 0), x, y (m, ball centre, table frame), vx, vy (m/s),
    wx, wy, wz (rad/s), phase (str: sliding, rolling, spinning, stationary) and phase_code
    (int8, index into carom.PHASES). ``array()`` gives the eight numeric columns as (n, 8).
    """

    __slots__ = ("ball", "t", "x", "y", "vx", "vy", "wx", "wy", "wz", "phase_code")
    columns = ("t", "x", "y", "vx", "vy", "wx", "wy", "wz")

    def __init__(self, ball: str, t: np.ndarray, s: np.ndarray, phase_code: np.ndarray) -> None:
        self.ball = ball
        self.t = t
        self.x, self.y, self.vx, self.vy, self.wx, self.wy, self.wz = (np.ascontiguousarray(s[:, k]) for k in range(7))
        self.phase_code = phase_code

    @property
    def phase(self) -> np.ndarray:
        return np.asarray(PHASES)[self.phase_code]

    def array(self) -> np.ndarray:
        """(n, 8): t, x, y, vx, vy, wx, wy, wz."""
        return np.column_stack([getattr(self, c) for c in self.columns])

    def __len__(self) -> int:
        return len(self.t)

    def __repr__(self) -> str:
        return f"Trajectory({self.ball!r}, {len(self)} frames, t = {self.t[0]:.3f} .. {self.t[-1]:.3f} s)" if len(
            self) else f"Trajectory({self.ball!r}, no frames)"


class Simulation:
    """A simulated shot (``carom.simulate``): every event exactly, every ball's path.

    - ``sim["white"]`` / ``sim.balls``: Trajectory per ball at ``sim.fps`` (sampled on first use);
    - ``sim.t``: the frame times (s);
    - ``sim.events``: numpy structured array t, type, ball, other (ball id or cushion), x, y,
      diamond (cushion contacts), speed (normal approach speed of impacts, m/s);
    - ``sim.state_at(t)``: {ball: BallState} at any time t (s), exact, or Trajectory per ball
      for an array of times;
    - ``sim.summary()``: what ``carom simulate --json`` writes;
    - ``sim.diagram()``, ``sim.sheet()``, ``sim.frame(t)``: pictures as (H, W, 3) uint8 arrays
      (Jupyter shows a Simulation as its diagram).
    """

    __slots__ = ("_h", "scene", "_fps", "_until", "_frames", "_events")

    def __init__(self, handle, scene: Scene, fps: float | None = None, until: float | None = None) -> None:
        # kept cheap: simulate_many makes one per shot; the frames are sampled on first use
        self._h = handle
        self.scene = scene
        self._fps = fps
        self._until = until
        self._frames = None
        self._events = None

    @property
    def fps(self) -> float:
        """Frame rate of ``balls`` / ``sim[ball]``, 1/s (the scene's frames.fps unless given)."""
        return self.scene.fps if self._fps is None else float(self._fps)

    @property
    def until(self) -> float | None:
        """End of the frames, s from the strike (None: the first frame at or after rest)."""
        return self.scene.until if self._until is None else float(self._until)

    @property
    def _where(self) -> str:
        return "fps" if self._fps is not None else f"{self.scene.source}: frames"

    # ---- times ----
    @property
    def ball_ids(self) -> list[str]:
        return list(self._h.ids)

    @property
    def rest_time(self) -> float:
        """Time the last ball came to rest, s."""
        return self._h.rest_time

    @property
    def start_time(self) -> float:
        return self._h.start_time

    # ---- frames ----
    def sample(self, fps: float | None = None, until: float | None = None) -> dict[str, Trajectory]:
        """Every ball at t = k / fps from the strike to `until` (s; default: the scene's
        frames.until, else the first frame at or after rest): the rows of ``carom simulate --out``."""
        where = "fps" if fps is not None else self._where
        fps = self.fps if fps is None else float(fps)
        u = self.until if until is None else until
        t, s, ph = self._h.sample(fps, -1.0 if u is None else float(u), where)
        return {b: Trajectory(b, t, s[:, i, :], np.ascontiguousarray(ph[:, i])) for i, b in enumerate(self._h.ids)}

    @property
    def balls(self) -> dict[str, Trajectory]:
        if self._frames is None:
            self._frames = self.sample()
        return self._frames

    def __getitem__(self, ball: str) -> Trajectory:
        try:
            return self.balls[ball]
        except KeyError:
            raise KeyError(f"no ball {ball!r} (balls: {', '.join(self.ball_ids)})") from None

    @property
    def t(self) -> np.ndarray:
        return next(iter(self.balls.values())).t

    # ---- events and states ----
    @property
    def events(self) -> np.ndarray:
        if self._events is None:
            e = self._h.events()
            a = np.empty(len(e["t"]), dtype=EVENT_DTYPE)
            for k in EVENT_DTYPE.names:
                a[k] = e[k]
            self._events = a
        return self._events

    def state_at(self, t: float | Sequence[float] | np.ndarray, before: bool = False):
        """The state of every ball at time t (s, shot time), exact between events (after an
        event at t; ``before=True``: just before it). A scalar t gives {ball: BallState}, an
        array of times {ball: Trajectory} at those times (pooltool's interpolate_ball_states)."""
        if np.ndim(t) == 0:
            return states_from_array(self._h.ids, self._h.state_at(float(t), before))
        times = np.asarray(t, dtype=float)
        rows = np.stack([self._h.state_at(float(x), before) for x in times]) if len(times) else np.zeros(
            (0, len(self.ball_ids), 8))
        return {b: Trajectory(b, times.copy(), rows[:, i, :7], rows[:, i, 7].astype(np.int8))
                for i, b in enumerate(self._h.ids)}

    def final_state(self) -> dict[str, BallState]:
        """Every ball at rest (or where the caps stopped the shot)."""
        return states_from_array(self._h.ids, self._h.final_state())

    def summary(self) -> dict:
        """The summary ``carom simulate --json`` writes: events, impacts, rest_time_s, cue_ball,
        cushions (t_s, cushion, x_m, y_m, along_m, diamond), balls_hit, point, rail_law, warnings."""
        return self._h.summary(self.scene.source)

    # ---- files ----
    def to_csv(self, path: str | os.PathLike | None = None, fps: float | None = None) -> str:
        """The trajectory CSV of ``carom simulate --out`` (t,ball,x,y,vx,vy,wx,wy,wz,phase, 10
        significant digits); written to `path` when given."""
        where = "fps" if fps is not None else self._where
        u = -1.0 if self.until is None else float(self.until)
        text = self._h.trajectory_csv(self.fps if fps is None else float(fps), u, where)
        return _write(path, text)

    def events_csv(self, path: str | os.PathLike | None = None) -> str:
        """The event CSV of ``carom simulate --events`` (t,type,ball,other,x,y,diamond)."""
        return _write(path, self._h.events_csv())

    # ---- pictures ----
    def diagram(self, width: int = 1600, caption: str | None = None, labels: str = "diamonds") -> np.ndarray:
        """The whole shot in one image (``carom diagram``): faded start, solid rest, paths dashed
        while sliding, contacts with diamond readings, legend, scale bar. `caption` defaults to
        the CLI's line; labels: diamonds, time, both or none. (H, W, 3) uint8."""
        if caption is None:
            caption = _carom.shot_caption(self._h, self.scene.source)
        return _carom.render_diagram(self._h, int(width), caption, labels)

    def sheet(self, grid: tuple[int, int] = (4, 3), tile_width: int = 480, events: bool = False,
              phases: bool = False, labels: str = "none") -> np.ndarray:
        """A contact sheet (``carom sheet``): cols x rows tiles evenly spaced in time, or with
        events=True at the strike and the impacts (phases=True: the phase changes too)."""
        cols, rows = grid
        return _carom.render_sheet(self._h, int(cols), int(rows), int(tile_width), bool(events), bool(phases), labels)

    def frame(self, t: float, size: tuple[int, int] = (1280, 640), camera: str = "top",
              labels: str = "diamonds", fps: float | None = None) -> np.ndarray:
        """One frame of ``carom render`` at shot time t (s): table, paths so far, balls, time stamp.
        size = (width, height) px; camera "top" or "persp". The balls' markings turn frame by
        frame: fps gives the frame of ``carom render --fps FPS`` nearest t (the same pixels);
        without it they turn in one stretch from the strike."""
        w, h = size
        return _carom.render_frame(self._h, float(t), 0.0 if fps is None else float(fps), int(w), int(h), camera,
                                   labels)

    def _repr_png_(self) -> bytes | None:
        """The diagram, for Jupyter (None without the renderer: the text repr is shown)."""
        return _carom.encode_png(self.diagram(width=900)) if _carom.have_render else None

    def __repr__(self) -> str:
        return (f"Simulation({self.scene.source!r}: {len(self.ball_ids)} balls, {len(self.events)} events, "
                f"rest at {self.rest_time:.3f} s, frames at {self.fps:g} fps)")


def _write(path, text: str) -> str:
    if path is not None:
        path = os.fspath(path)
        tmp = f"{path}.tmp-{os.getpid()}"
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    return text


def simulate(scene: Scene | str | os.PathLike | dict, fps: float | None = None,
             until: float | None = None) -> Simulation:
    """Simulates a scene (a Scene, a scene file or a dict) from its strike until every ball rests,
    with the exact event-driven evolver (or the general one when a motion law is on).

    fps (1/s) and until (s) set the frames of ``sim.balls`` / ``sim["white"]`` (default: the
    scene's ``frames``); the events and ``state_at`` are exact whatever the rate."""
    sc = as_scene(scene)
    return Simulation(_carom.simulate(sc._handle), sc, fps, until)


class Simulations(_SequenceABC):
    """The shots of ``simulate_many``, in the order of their scenes: a sequence of Simulation
    (indexing, slicing, iteration, len), each made when first read (a batch of 10 000 shots
    costs the simulations, not 10 000 Python objects)."""

    __slots__ = ("_batch", "_scenes", "_fps", "_made")

    def __init__(self, batch, scenes: list[Scene], fps: float | None) -> None:
        self._batch = batch
        self._scenes = scenes
        self._fps = fps
        self._made = {}

    def __len__(self) -> int:
        return len(self._scenes)

    def __getitem__(self, i):
        if isinstance(i, slice):
            return [self[k] for k in range(*i.indices(len(self)))]
        n = len(self)
        k = i + n if i < 0 else i
        if not 0 <= k < n:
            raise IndexError(f"shot {i} of {n}")
        sim = self._made.get(k)
        if sim is None:
            sim = self._made[k] = Simulation(self._batch.get(k), self._scenes[k], self._fps)
        return sim

    def __repr__(self) -> str:
        return f"Simulations({len(self)} shots)"


def simulate_many(scenes: Iterable[Scene | str | os.PathLike | dict], fps: float | None = None,
                  jobs: int | None = None) -> Simulations:
    """Simulates many scenes at once on `jobs` threads (default: every core) with the GIL
    released; the results are the same as one ``simulate`` each, in the same order, as a
    sequence of Simulation (``list(...)`` makes a list)."""
    scs = [as_scene(s) for s in scenes]
    batch = _carom.simulate_many([s._handle for s in scs], 0 if jobs is None else int(jobs))
    return Simulations(batch, scs, fps)


__all__ = ["Simulation", "Simulations", "Trajectory", "BallState", "simulate", "simulate_many", "EVENT_DTYPE"]
