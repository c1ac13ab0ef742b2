#!/usr/bin/env python3
"""The one-shot diagnosis on tracks with a tracker's time-correlated error.

Makes single shots with `carom synth` from bundled scenes: white noise, 1 mm rounding and (at
50 Hz) 2 mm thinning as a camera tracker gives, plus per ball and axis an AR(1) error
(`--ar-sd`, `--ar-tau`). Controls hide nothing and must read `no missing effect`; shots with a
hidden effect must still name it. Runs `carom diagnose` on each (with `--before` also with
`--white-floor`, the floor as it was) and prints a markdown table: the floor, the
correlated error found, the baseline RMSE in floors, and the verdict.

    scripts/correlated_noise.py [--carom build/carom] [--before] [--seeds 1,2] [--fps 50,120] \
                                [--hidden | --only-hidden] [--fit-strike] [--jobs 2]

The scenes' strikes are the truth and are held (--hold-initial): the AR error also moves the
balls at rest, and the strike fit from scratch (--fit-strike) then takes a drifting object ball
for the struck one (baselines of 0.6-1 m at any floor).

Long: 10-40 s per diagnosis on 2 cores. Progress on stderr; exits 0.
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import tempfile

SCENES = ["scenes/han2005_three_cushion.json", "scenes/match_three_cushion.json"]
# (label, synth --effect specs, the name a right verdict gives)
HIDDEN = [
    ("table_slope", ["table_slope:slope_y=6e-4"], "table_slope"),
    ("e_ball 0.85", ["e_ball=0.85"], "e_ball"),
    ("mu_cloth 0.12", ["mu_cloth=0.12"], "mu_cloth"),
    ("rail_constant", ["rail_constant:e=0.8,mu=0.2"], "rail_constant"),
]


def sampling(fps):
    # tracking-like at 50 Hz (rounded, thinned); plain frames otherwise (rounded)
    s = ["--fps", str(fps), "--noise", "0.0005", "--round", "0.001"]
    if fps <= 60:
        s += ["--min-move", "0.002"]
    return s


def run_case(carom, scene, effects, fps, seed, ar_sd, ar_tau, work, extra):
    measured = os.path.join(work, "measured.csv")
    cmd = [carom, "synth", scene, "-o", measured, "--seed", str(seed)] + sampling(fps)
    for e in effects:
        cmd += ["--effect", e]
    if ar_sd > 0:
        cmd += ["--ar-sd", str(ar_sd), "--ar-tau", str(ar_tau)]
    subprocess.run(cmd, check=True, capture_output=True)
    report = os.path.join(work, "report")
    out = subprocess.run([carom, "diagnose", scene, measured, "--report", report, "-q"] + extra, check=True,
                         capture_output=True, text=True).stdout
    with open(os.path.join(report, "report.json")) as f:
        j = json.load(f)
    return {"verdict": out.strip().splitlines()[-1], "floor": j["noise_floor_m"], "baseline": j["baseline_rmse_m"],
            "correlated": j.get("correlated_noise")}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--carom", default="build/carom")
    ap.add_argument("--before", action="store_true", help="also with --white-floor (the floor before)")
    ap.add_argument("--fit-strike", action="store_true",
                    help="fit the strike from scratch (default: --hold-initial, the scenes' strikes are the truth)")
    ap.add_argument("--seeds", default="1,2")
    ap.add_argument("--fps", default="50,120")
    ap.add_argument("--ar-sd", type=float, default=0.0015)
    ap.add_argument("--ar-tau", type=float, default=0.3)
    ap.add_argument("--hidden", action="store_true", help="also the shots with a hidden effect")
    ap.add_argument("--only-hidden", action="store_true")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    cases = []
    for scene in SCENES:
        for fps in [int(x) for x in a.fps.split(",")]:
            for seed in [int(x) for x in a.seeds.split(",")]:
                if not a.only_hidden:
                    cases.append(("none", [], "no missing effect", scene, fps, seed))
                if a.hidden or a.only_hidden:
                    h = HIDDEN[(seed + fps + SCENES.index(scene)) % len(HIDDEN)]
                    cases.append((h[0], h[1], h[2], scene, fps, seed))
    hold = [] if a.fit_strike else ["--hold-initial"]
    binaries = [("correlated floor", hold)] + ([("white floor", hold + ["--white-floor"])] if a.before else [])
    jobs = [(b, c) for c in cases for b in binaries]

    def one(job):
        (label, extra), (hidden, effects, right, scene, fps, seed) = job
        with tempfile.TemporaryDirectory() as work:
            r = run_case(a.carom, scene, effects, fps, seed, a.ar_sd, a.ar_tau, work, extra)
        print(f"{label} {os.path.basename(scene)} {fps} fps seed {seed} {hidden}: {r['verdict']}", file=sys.stderr)
        return job, r

    with concurrent.futures.ThreadPoolExecutor(a.jobs) as ex:
        results = list(ex.map(one, jobs))
    print("| scene | fps | seed | hidden | carom | floor (mm) | correlated sd (mm) / tau (s) | baseline (floors) "
          "| verdict | right |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    right_n = {}
    for ((label, _), (hidden, _, right, scene, fps, seed)), r in results:
        ce = r["correlated"]
        ok = (r["verdict"] == "no missing effect") if right == "no missing effect" else (
            r["verdict"].startswith("most likely missing: ") and right in r["verdict"][21:].split("+"))
        k = (label, hidden == "none")
        right_n.setdefault(k, [0, 0])
        right_n[k][0] += ok
        right_n[k][1] += 1
        print(f"| {os.path.basename(scene)} | {fps} | {seed} | {hidden} | {label} | {r['floor'] * 1e3:.2f} | "
              + (f"{ce['sd_m'] * 1e3:.2f} / {ce['tau_s']:.2f}" if ce else "-")
              + f" | {r['baseline'] / r['floor']:.2f} | `{r['verdict']}` | {'yes' if ok else '**no**'} |")
    print()
    for (label, control), (n, m) in sorted(right_n.items()):
        print(f"{label}: {'controls' if control else 'hidden effects'} right {n} of {m}")


if __name__ == "__main__":
    main()
