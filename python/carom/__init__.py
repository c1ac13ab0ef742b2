"""carom: carom and three-cushion billiards physics (Han 2005) from Python.

numpy in, numpy out, with the CLI's validation, files and numbers (docs/python.md)::

    import carom
    scene = carom.Scene.load("scenes/han2005_three_cushion.json")
    sim = carom.simulate(scene, fps=600)
    sim["white"].x, sim["white"].y          # arrays, m
    sim.events                              # structured array: t, type, ball, other, x, y, ...
    sim.state_at(1.25)["red"]               # BallState at t = 1.25 s
    carom.simulate_many([scene] * 1000, jobs=2)

    measured = carom.synth(scene, {"rail_constant": {"e": 0.75}}, noise=0.001, fps=60)
    report = carom.compare(scene, measured, fit_initial=True)   # report.json as a dict
    verdict = carom.diagnose(scene, measured)["verdict"]

Units are SI everywhere (m, s, kg, rad, m/s, rad/s); angles in degrees only where a key says
``_deg``. Bad input raises ValueError with one line naming the file and the key.
"""
import sys as _sys

try:
    import numpy as _numpy  # noqa: F401
except ImportError:
    # an interpreter of the build's version without numpy (pyenv, a venv): the numpy the module
    # was built against (Debian's python3-numpy) serves it
    from ._build import NUMPY_SITE as _site, PYTHON_VERSION as _version

    if tuple(_sys.version_info[:2]) != _version or _site in _sys.path:
        raise
    _sys.path.append(_site)
    import numpy as _numpy  # noqa: F401

from . import _carom
from .analysis import CaromWarning, Report, compare, diagnose, empirical, fit, synth
from .images import encode_png, write_png
from .laws import apply_law, baseline_params, laws
from .measurement import Measurement, Track, read_measurement
from .scene import PHASES, BallState, Scene, load_scene
from .simulation import EVENT_DTYPE, Simulation, Simulations, Trajectory, simulate, simulate_many

__version__ = "0.1"
HAVE_RENDER: bool = _carom.have_render

__all__ = [
    "Scene", "load_scene", "BallState", "PHASES",
    "Simulation", "Simulations", "Trajectory", "simulate", "simulate_many", "EVENT_DTYPE",
    "Measurement", "Track", "read_measurement",
    "compare", "fit", "diagnose", "empirical", "synth", "Report", "CaromWarning",
    "laws", "baseline_params", "apply_law",
    "encode_png", "write_png", "HAVE_RENDER",
]
