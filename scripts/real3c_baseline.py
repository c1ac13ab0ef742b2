#!/usr/bin/env python3
"""Baseline model against the real three-cushion shots (docs/measurements.md, "Real data").

Runs `carom compare SCENE MEASURED --fit-initial --report DIR` on every shot of a real3c folder
and summarises the reports: cue-ball RMSE (median, quartiles, against the source project's
reference), cushion sequences that match, fit time.

  scripts/real3c_baseline.py BUILD/carom ../shared/data/real3c OUT_DIR [--jobs 2] [--early]

--early fits the strike to the data through the cue ball's third event only (--fit-window 0);
by default it is fitted to the whole shot, as the reference was.

Writes OUT_DIR/shots.csv (one row per shot) and prints the summary in Markdown.
"""
import csv
import json
import os
import statistics
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor


EXTRA = []


def run_one(carom, data, out, shot):
    d = os.path.join(data, "shots", shot)
    rep = os.path.join(out, shot)
    t = time.time()
    try:
        p = subprocess.run([carom, "compare", os.path.join(d, "scene.json"), os.path.join(d, "measured.csv"),
                            "--fit-initial", "--report", rep] + EXTRA, capture_output=True, text=True)
    except OSError as e:
        return {"shot": shot, "error": str(e)}
    wall = time.time() - t
    if p.returncode != 0:
        return {"shot": shot, "error": p.stderr.strip()}
    with open(os.path.join(rep, "report.json")) as f:
        j = json.load(f)
    return {"shot": shot, "report": j, "wall_s": wall}


def quantile(xs, q):
    xs = sorted(xs)
    k = (len(xs) - 1) * q
    lo = int(k)
    hi = min(lo + 1, len(xs) - 1)
    return xs[lo] + (xs[hi] - xs[lo]) * (k - lo)


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    jobs = 2
    if "--jobs" in sys.argv:
        jobs = int(sys.argv[sys.argv.index("--jobs") + 1])
        args.remove(str(jobs))
    if "--early" in sys.argv:
        EXTRA.extend(["--fit-window", "0"])
    if len(args) != 3:
        sys.exit(__doc__)
    carom, data, out = args
    if not os.path.isdir(os.path.join(data, "shots")):
        sys.exit(f"no real3c data at {data}")
    os.makedirs(out, exist_ok=True)
    ref = {}
    with open(os.path.join(data, "shots.csv")) as f:
        for r in csv.DictReader(f):
            ref[r["shot"]] = r
    shots = sorted(ref)
    with ThreadPoolExecutor(jobs) as ex:
        results = list(ex.map(lambda s: run_one(carom, data, out, s), shots))
    rows, errors = [], []
    for r in results:
        if "error" in r:
            errors.append(r)
            continue
        j = r["report"]
        cue = ref[r["shot"]]["cue_ball"]
        fit = j.get("fit") or {}
        tc = j["three_cushion"]
        rows.append({
            "shot": r["shot"], "cue_ball": cue, "fitted_ball": fit.get("ball", ""),
            "cue_rmse_cm": 100 * j["balls"][cue]["rmse_m"], "all_rmse_cm": 100 * j["rmse_m"],
            "reference_cue_rmse_cm": float(ref[r["shot"]]["reference_cue_rmse_cm"]),
            "noise_floor_mm": 1000 * j["noise_floor_m"],
            "sequence_matches": tc["sequence_matches"], "outcome_matches": tc["outcome_matches"],
            "measured_sequence": tc["measured"]["sequence"], "simulated_sequence": tc["simulated"]["sequence"],
            "divergence": (j["first_divergence"] or {}).get("event", ""),
            "fit_s": fit.get("seconds", float("nan")), "wall_s": r["wall_s"],
        })
    with open(os.path.join(out, "shots.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    cue = [r["cue_rmse_cm"] for r in rows]
    refs = [r["reference_cue_rmse_cm"] for r in rows]
    fits = [r["fit_s"] for r in rows]
    better = sum(1 for r in rows if r["cue_rmse_cm"] < r["reference_cue_rmse_cm"])
    print(f"shots compared: {len(rows)} of {len(shots)} ({len(errors)} failed)")
    for e in errors:
        print(f"  {e['shot']}: {e['error']}")
    print(f"cue-ball RMSE, cm: median {statistics.median(cue):.1f}, quartiles {quantile(cue, .25):.1f} / "
          f"{quantile(cue, .75):.1f}, 10 % / 90 % {quantile(cue, .1):.1f} / {quantile(cue, .9):.1f}, "
          f"max {max(cue):.1f}")
    print(f"reference (same shots), cm: median {statistics.median(refs):.1f}")
    print(f"shots below their reference: {better} of {len(rows)}")
    for lim in (5, 10, 20, 50):
        print(f"  cue RMSE < {lim} cm: {sum(1 for x in cue if x < lim)}")
    print(f"cushion sequence matches: {sum(r['sequence_matches'] for r in rows)} of {len(rows)}; "
          f"outcome (point / no point) matches: {sum(r['outcome_matches'] for r in rows)}")
    print(f"fitted ball = cue ball of shots.csv: {sum(r['fitted_ball'] == r['cue_ball'] for r in rows)} of {len(rows)}")
    print(f"fit time, s: median {statistics.median(fits):.3f}, max {max(fits):.3f}")


if __name__ == "__main__":
    main()
