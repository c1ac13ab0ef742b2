"""The law registry and impact laws applied to pre-impact states (``carom law``)."""
from __future__ import annotations

from typing import Mapping

import numpy as np

from . import _carom

CUSHION_COLUMNS = ("vx", "vy", "wx", "wy", "wz")
BALL_COLUMNS = ("vx1", "vy1", "wx1", "wy1", "wz1", "vx2", "vy2", "wx2", "wy2", "wz2", "x1", "y1", "x2", "y2")


def laws() -> list[dict]:
    """Every registered law: name, kind (motion, cushion_impact, ball_impact, shot), summary,
    source, candidate (tried by diagnose) and params (name, default, unit, lo, hi, summary)."""
    return _carom.laws()


def baseline_params() -> list[dict]:
    """The baseline parameters a scene's physics.params sets (han2005 defaults, units, bounds)."""
    return _carom.baseline_params()


def apply_law(name: str, states: Mapping[str, object], *, table: str = "han2005", **params: float) -> dict:
    """Applies an impact law to pre-impact states, as ``carom law NAME --states`` does.

    Cushion laws (han2005, rail_constant, mathavan2010, ...): states has ``cushion`` (bottom,
    right, top, left) and vx, vy (m/s), wx, wy, wz (rad/s, table frame; missing spins are 0).
    Ball-ball laws (han2005_ball, ...): vx1, vy1, wx1, wy1, wz1, vx2, ..., wz2 and the centres
    x1, y1, x2, y2 (m) that give the line of centres. Scalars broadcast against arrays.
    params: the law's parameters or baseline ones (eps, e_ball, e_rail, mu_rail, ...);
    table: han2005 or match (balls and cushion height).

    Returns the same columns after the impact as float arrays (cushion passed through)."""
    over = [(k, float(v)) for k, v in params.items()]
    kinds = {l["name"]: l["kind"] for l in _carom.laws()}
    if kinds.get(name) == "ball_impact":
        cols = np.broadcast_arrays(*[np.asarray(states.get(c, 0.0), dtype=float) for c in BALL_COLUMNS])
        out = _carom.apply_ball_law(name, over, table, [np.ravel(c) for c in cols])
        shape = cols[0].shape
        res = {c: np.reshape(a, shape) for c, a in zip(BALL_COLUMNS[:10], out)}
        res.update({c: np.asarray(states.get(c, 0.0), dtype=float) for c in BALL_COLUMNS[10:]})
        return res
    if "cushion" not in states:
        raise ValueError(f"{name}: states: a cushion law needs \"cushion\" (bottom, right, top, left)")
    arrays = [np.asarray(states.get(c, 0.0), dtype=float) for c in CUSHION_COLUMNS]
    cushion = np.asarray(states["cushion"], dtype=object)
    b = np.broadcast_arrays(cushion, *arrays)
    shape = b[0].shape
    out = _carom.apply_cushion_law(name, over, table, [str(c) for c in np.ravel(b[0])], [np.ravel(a) for a in b[1:]])
    res = {"cushion": b[0].copy()}
    res.update({c: np.reshape(a, shape) for c, a in zip(CUSHION_COLUMNS, out)})
    return res


__all__ = ["laws", "baseline_params", "apply_law"]
