#!/usr/bin/env python3
"""carom from Python, as a plain script: simulate a bundled shot, read it as arrays, change the
physics, run many shots on threads, draw it, and hold it against a synthetic measurement.

    PYTHONPATH=build/python python3 examples/python_quickstart.py [OUT_DIR]

Writes OUT_DIR/diagram.png (default out/quickstart) and prints what it found.
"""
import sys
from pathlib import Path

import numpy as np

import carom

ROOT = Path(__file__).resolve().parents[1]
out = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "out" / "quickstart"
out.mkdir(parents=True, exist_ok=True)

# a scene file, and its shot simulated from the strike to rest
scene = carom.Scene.load(ROOT / "scenes" / "han2005_three_cushion.json")
sim = carom.simulate(scene, fps=200)
white = sim["white"]
print(f"{scene}\n{sim}")
print(f"white travels {np.sum(np.hypot(np.diff(white.x), np.diff(white.y))):.2f} m, "
      f"fastest {np.max(np.hypot(white.vx, white.vy)):.2f} m/s, rolling {np.mean(white.phase == 'rolling'):.0%} of frames")
cushions = sim.events[(sim.events["type"] == "ball_cushion") & (sim.events["ball"] == "white")]
print("white's cushions:", ", ".join(f"{c['other']} at {c['diamond']:.2f} diamonds" for c in cushions))
print("point made:", sim.summary()["point"])

# the state at any instant, exactly
s = sim.state_at(1.0)["white"]
print(f"at t = 1 s white is at ({s.x:.3f}, {s.y:.3f}) m, {s.phase}")

# other physics: a livelier rail, a tilted bed; the scene is checked like a file
lively = scene.with_law("rail_constant", e=0.9, mu=0.2)
tilted = scene.with_law("table_slope", slope_y=0.001)
for name, sc in (("rail e = 0.9", lively), ("bed tilted 1 mrad", tilted)):
    r = carom.simulate(sc).final_state()["white"]
    print(f"{name:18s}: white rests at ({r.x:.3f}, {r.y:.3f}) m")
try:
    scene.with_params(mu_cloth=2.0)
except ValueError as e:
    print("refused:", e)

# many shots at once: a fan of aims, on every core with the GIL released
fan = [scene.with_shot(aim_deg=a) for a in np.arange(300.0, 340.0, 0.5)]
sims = carom.simulate_many(fan)
made = [f.to_dict()["shot"]["aim_deg"] for f, s in zip(fan, sims) if s.summary()["point"]]
print(f"{len(fan)} aims from 300 to 340 deg: {len(made)} make the point")

# a picture as an array, and as PNG
if carom.HAVE_RENDER:
    img = sim.diagram(width=1000)
    carom.write_png(out / "diagram.png", img)
    print(f"wrote {out / 'diagram.png'} {img.shape}")

# a measurement with a hidden rail law: the comparison finds where the model leaves the data
measured = carom.synth(scene, {"rail_constant": {"e": 0.75}}, noise=0.001, fps=60, seed=1)
report = carom.compare(scene, measured, fit_initial=True)
print(f"compare: RMSE {report['rmse_m'] * 1e3:.1f} mm against a {report['noise_floor_m'] * 1e3:.2f} mm noise floor")
print("         " + report["first_divergence"]["sentence"])
fixed = carom.compare(scene.with_law("rail_constant", e=0.75), measured, fit_initial=True)
print(f"with the hidden law on: RMSE {fixed['rmse_m'] * 1e3:.2f} mm")
