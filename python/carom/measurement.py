"""Measured tracks: every format ``carom compare`` reads (docs/measurements.md), as arrays."""
from __future__ import annotations

import os
from typing import Mapping, NamedTuple, Sequence

import numpy as np

from . import _carom
from .scene import Scene


class Track(NamedTuple):
    """One ball's measured centre: t (s, the measurement's clock), x, y (m, table frame), and
    gaps (times of rows without a usable position, s)."""

    ball: str
    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    gaps: np.ndarray


class Measurement:
    """Measured ball tracks, as a tracker gave them (sorted, duplicates merged; ``notes`` says
    what was repaired).

    ``Measurement.read(path)`` reads carom's ``t,ball,x,y`` CSV, pixel tracks (``t,ball,u,v``
    with the four cushion-nose corners), Tracker and Kinovea exports and MyWebSport JSON (the
    format is detected; ``format=`` forces one). ``Measurement.from_arrays({"white": (t, x, y)})``
    builds one from arrays. ``m["white"]`` is a Track; ``m.to_csv()`` gives carom's CSV.
    """

    def __init__(self, handle) -> None:
        self._h = handle
        self._tracks = None

    @classmethod
    def read(cls, path: str | os.PathLike, format: str = "auto", corners: Sequence[float] | None = None,
             table: Scene | tuple[float, float] | None = None, shot: str | None = None) -> "Measurement":
        """Reads a measurement file.

        format: auto, carom, pixel, tracker, kinovea, mywebsport. corners: pixel tracks'
        u0,v0,...,u3,v3 of the lower-left, lower-right, upper-right, upper-left nose corners (px).
        table: the Scene (or (length, width) in m) the pixel corners span (default 2.84 x 1.42).
        shot: MyWebSport PathTrackingId in a match file."""
        length, width = _table_size(table)
        return cls(_carom.read_measurement(os.fspath(path), format, None if corners is None else [float(c) for c in corners],
                                           length, width, shot or ""))

    @classmethod
    def parse(cls, text: str, source: str = "<string>", format: str = "auto",
              corners: Sequence[float] | None = None, table: Scene | tuple[float, float] | None = None,
              shot: str | None = None) -> "Measurement":
        """Reads a measurement from the text of a file (arguments as ``read``)."""
        length, width = _table_size(table)
        return cls(_carom.parse_measurement(text, source, format, None if corners is None else [float(c) for c in corners],
                                            length, width, shot or ""))

    @classmethod
    def from_arrays(cls, tracks: Mapping[str, tuple], source: str = "<arrays>") -> "Measurement":
        """From {ball id: (t, x, y)} arrays (s, m, m); NaN x or y marks a gap."""
        return cls(_carom.measurement_from_arrays(dict(tracks), source))

    @property
    def source(self) -> str:
        return self._h.source

    @property
    def format(self) -> str:
        """The reader that produced it: carom, pixel, tracker, kinovea, mywebsport."""
        return self._h.format

    @property
    def notes(self) -> list[str]:
        """Repairs and assumptions, one sentence each."""
        return list(self._h.notes)

    @property
    def sample_count(self) -> int:
        return self._h.sample_count

    @property
    def tracks(self) -> dict[str, Track]:
        if self._tracks is None:
            self._tracks = {b: Track(b, t, x, y, g) for b, t, x, y, g in self._h.tracks()}
        return self._tracks

    @property
    def ball_ids(self) -> list[str]:
        return list(self.tracks)

    def __getitem__(self, ball: str) -> Track:
        try:
            return self.tracks[ball]
        except KeyError:
            raise KeyError(f"no track {ball!r} (tracks: {', '.join(self.tracks)})") from None

    def to_csv(self, path: str | os.PathLike | None = None, format: str = "carom") -> str:
        """carom's measurement CSV (t,ball,x,y), or the layout of another reader (tracker,
        kinovea, mywebsport: every reader round-trips); written to `path` when given."""
        text = self._h.text(format)
        if path is not None:
            with open(os.fspath(path), "w") as f:
                f.write(text)
        return text

    def __repr__(self) -> str:
        return (f"Measurement({self.source!r}, {self.format}: {self.sample_count} samples of "
                f"{', '.join(self.tracks)})")


def _table_size(table) -> tuple[float, float]:
    if table is None:
        return 2.84, 1.42
    if isinstance(table, Scene):
        return table.table["length"], table.table["width"]
    length, width = table
    return float(length), float(width)


def read_measurement(path: str | os.PathLike, format: str = "auto", corners: Sequence[float] | None = None,
                     table: Scene | tuple[float, float] | None = None, shot: str | None = None) -> Measurement:
    """``Measurement.read``: any format ``carom compare`` reads."""
    return Measurement.read(path, format=format, corners=corners, table=table, shot=shot)


def as_measurement(m, scene: Scene, **read) -> Measurement:
    """A Measurement, or one read from a path with the scene's table size."""
    if isinstance(m, Measurement):
        return m
    return Measurement.read(m, table=scene, **read)
