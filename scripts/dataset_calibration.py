#!/usr/bin/env python3
"""Calibration of dataset fits against a known truth.

Makes synthetic datasets with `carom synth --dataset` (tracking-like sampling: 50 Hz, 0.5 mm
noise, 1 mm rounding, 2 mm thinning; scenes with ball positions only), fits each with exactly
the hidden set freed (`carom fit --dataset --params ...`, strikes and clock offsets of every shot
fitted too), and reports for every parameter how far the fit lands from the truth and whether the
stated 95 % interval (fit.json `ci95`) contains it. Also the RMSE against the one the truth gives
with only the strikes fitted (`--physics TRUTH --params none`), in noise floors.

    scripts/dataset_calibration.py [--carom build/carom] [--shots 20] [--seeds 1,2,3] [--out DIR]
                                   [--scene FILE] [--fps 50] [--sets 1,2,3,control]

--sets picks hidden sets by number (1-3, in the order below) and `control`: nothing hidden, the
scene preset's mu_cloth and M_R freed (the truth is the preset's own value). --fps changes only
the frame rate of the tracking-like sampling. Each dataset's wall time is in the table.

Prints a markdown table (docs/diagnosis.md carries one) and exits 0. Long: about a minute per
dataset on 2 cores. Progress on stderr.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

# hidden sets: (name, synth --effect specs, fit --params, truth as fit.json params)
SETS = [
    ("rail e, mu + cloth + throw",
     ["rail_constant:e=0.84,mu=0.22", "mu_cloth=0.16", "ball_friction_constant:mu_ball=0.05"],
     "rail_constant,mu_cloth,ball_friction_constant",
     {"e": (0.84, "rail_constant"), "mu": (0.22, "rail_constant"), "mu_cloth": (0.16, None),
      "mu_ball": (0.05, "ball_friction_constant")}),
    ("rail e, mu + cloth",
     ["rail_constant:e=0.80,mu=0.30", "mu_cloth=0.20"],
     "rail_constant,mu_cloth",
     {"e": (0.80, "rail_constant"), "mu": (0.30, "rail_constant"), "mu_cloth": (0.20, None)}),
    ("cloth + rolling resistance",
     ["mu_cloth=0.12", "M_R=0.0006"],
     "mu_cloth,M_R",
     {"mu_cloth": (0.12, None), "M_R": (0.0006, None)}),
]

# nothing hidden: the data follow the scene's preset; mu_cloth and M_R freed from it (their
# truth is the preset's value, read from the scene's table preset)
PRESET_CLOTH = {"han2005": (0.069, 0.00038), "match": (0.069, 0.00038)}


def control_set(scene):
    preset = json.load(open(scene)).get("physics", {}).get("preset", "han2005")
    mu, mr = PRESET_CLOTH[preset]
    return ("control: nothing hidden", [], "mu_cloth,M_R", {"mu_cloth": (mu, None), "M_R": (mr, None)})


def run(cmd, log):
    print("+ " + " ".join(cmd), file=sys.stderr)
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    with open(log, "w") as f:
        f.write(r.stdout + r.stderr)
    if r.returncode != 0:
        sys.exit("failed (exit %d): %s\n%s" % (r.returncode, " ".join(cmd), r.stderr[-2000:]))
    return r.stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    src = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--carom", default=os.path.join(src, "build", "carom"))
    ap.add_argument("--scene", default=os.path.join(src, "scenes", "match_three_cushion.json"))
    ap.add_argument("--shots", type=int, default=20)
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="")
    ap.add_argument("--fps", default="50")
    ap.add_argument("--sets", default="1,2,3")
    a = ap.parse_args()
    chosen = []
    for k in a.sets.split(","):
        chosen.append(control_set(a.scene) if k == "control" else SETS[int(k) - 1])
    work = a.out or tempfile.mkdtemp(prefix="carom_calibration_")
    os.makedirs(work, exist_ok=True)
    rows, cover, total = [], 0, 0
    for name, effects, params, truth in chosen:
        for seed in [int(s) for s in a.seeds.split(",")]:
            t0 = time.time()
            d = os.path.join(work, "%s_%s_%d" % ("control" if not effects else params.replace(",", "_"), a.fps, seed))
            shutil.rmtree(d, ignore_errors=True)
            cmd = [a.carom, "synth", a.scene, "--dataset", d, "--shots", str(a.shots), "--seed", str(seed),
                   "--fps", a.fps, "--noise", "0.0005", "--round", "0.001", "--min-move", "0.002"]
            for e in effects:
                cmd += ["--effect", e]
            run(cmd, d + ".synth.log")
            tj = {"params": {k: ({"value": v, "law": law} if law else {"value": v}) for k, (v, law) in truth.items()}}
            with open(d + ".truth_fit.json", "w") as f:
                json.dump(tj, f)
            run([a.carom, "fit", "--dataset", d, "--physics", d + ".truth_fit.json", "--params", "none", "-q",
                 "--no-predict", "--jobs", str(a.jobs), "--out", d + ".truth"], d + ".truth.log")
            run([a.carom, "fit", "--dataset", d, "--params", params, "-q", "--jobs", str(a.jobs), "--out", d + ".fit"],
                d + ".fit.log")
            ft = json.load(open(os.path.join(d + ".truth", "fit.json")))
            ff = json.load(open(os.path.join(d + ".fit", "fit.json")))
            floor = ff["noise_floor_m"]
            wall = time.time() - t0
            for k, (v, _) in truth.items():
                p = ff["params"][k]
                lo, hi = p["ci95"]
                inside = lo is not None and hi is not None and lo <= v <= hi
                cover += inside
                total += 1
                rows.append((name, seed, k, v, p["value"], p["stderr"], p.get("stderr_gauss_newton"),
                             p.get("stderr_shots"), p.get("stderr_resolution"), inside, ff["rmse_m"], ft["rmse_m"], floor,
                             ff["prediction"]["cue_rmse_m"]["median"] if "prediction" in ff else None, wall))
            print("%s seed %d: RMSE %.2f mm (truth %.2f mm), %.0f s" % (name, seed, ff["rmse_m"] * 1e3,
                  ft["rmse_m"] * 1e3, wall), file=sys.stderr)
    print("| hidden set | seed | parameter | truth | fitted | off | stated error | Gauss-Newton | shot resampling "
          "| resolution | 95 % interval holds the truth | RMSE fit / truth (mm) | median cue-ball prediction (mm) "
          "| dataset wall (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    g = lambda x: "-" if x is None else "%.3g" % x
    for (name, seed, k, v, val, se, gn, sh, rs, inside, rf, rt, floor, pred, wall) in rows:
        print("| %s | %d | %s | %g | %.6g | %+.4f %% | %s | %s | %s | %s | %s | %.2f / %.2f | %s | %.0f |" % (
            name, seed, k, v, val, 100 * (val - v) / v, g(se), g(gn), g(sh), g(rs), "yes" if inside else "**no**",
            rf * 1e3, rt * 1e3, "-" if pred is None else "%.2f" % (pred * 1e3), wall))
    for k in sorted({r[2] for r in rows}):
        sel = [r for r in rows if r[2] == k]
        print("coverage of %s: %d of %d" % (k, sum(r[9] for r in sel), len(sel)))
    print("\ncoverage of the stated 95 %% intervals: %d of %d (%.0f %%)" % (cover, total, 100.0 * cover / max(1, total)))


if __name__ == "__main__":
    main()
