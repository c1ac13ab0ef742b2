#!/usr/bin/env python3
"""How often the diagnosis names a hidden bed dip as a local effect near its centre.

Single shots: the bundled scenes measured with `carom synth --effect bed_dip:...` (sigma 12 cm,
1 mm noise) at the frame rates and noise seeds given, each diagnosed with every candidate
(`carom diagnose`, no --only). A hit: the verdict names bed_dip and report.json's local_effects
puts it within 15 cm of the hidden centre with its depth within 30 %. Controls: the same scenes
with nothing hidden; a control fails when the verdict names bed_dip. Datasets (--datasets N):
`carom synth SCENE --dataset DIR --shots S` with the dip hidden, `carom diagnose --dataset`.

    scripts/dip_hit_rate.py [--carom build/carom] [--seeds 1,2] [--fps 120,600] [--datasets 0]
                            [--shots 6] [--only a,b] [--out DIR]

Prints one line per run and a markdown summary (docs/diagnosis.md carries one). Long: one to a
few minutes per shot on 2 cores. Progress on stderr.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# (scene, x0, y0, depth): a ball rolls over or beside each centre (docs/diagnosis.md)
DIPS = [
    ("han2005_three_cushion.json", 1.45, 0.76, 0.0013),
    ("han2005_one_cushion.json", 1.60, 0.78, 0.0015),
    ("han2005_two_cushion.json", 1.30, 0.31, 0.0010),
]


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.stderr.write(p.stderr)
    return p


def judge(report, x0, y0, depth):
    """'hit', or what went wrong"""
    j = json.load(open(report))
    chosen = j.get("chosen", j.get("set", []))
    local = j.get("local_effects", [])
    if "bed_dip" not in chosen or not local:
        return "miss: " + j["verdict"], None
    e = local[0]
    dist = math.hypot(e["x_m"] - x0, e["y_m"] - y0)
    rel = e["depth_m"] / abs(depth) - 1.0
    what = "%s, %.0f mm off, depth %+.0f %%" % (e["sentence"], dist * 1e3, rel * 100)
    ok = dist < 0.15 and abs(rel) < 0.3 and e["kind"] == ("dip" if depth > 0 else "bump")
    return ("hit" if ok else "off") + ": " + what, (dist, rel)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--carom", default=os.path.join(ROOT, "build", "carom"))
    ap.add_argument("--seeds", default="1,2")
    ap.add_argument("--fps", default="120,600")
    ap.add_argument("--datasets", type=int, default=0)
    ap.add_argument("--shots", type=int, default=6)
    ap.add_argument("--only", default="")
    ap.add_argument("--out", default="")
    a = ap.parse_args()
    out = a.out or tempfile.mkdtemp(prefix="dip-hit-")
    os.makedirs(out, exist_ok=True)
    seeds = [int(s) for s in a.seeds.split(",") if s]
    fpss = [float(f) for f in a.fps.split(",") if f]
    only = ["--only", a.only] if a.only else []
    rows = []  # (kind, label, outcome)
    for scene, x0, y0, depth in DIPS:
        for fps in fpss:
            for seed in seeds:
                for hidden in (True, False):
                    if not hidden and fps != fpss[0]:
                        continue
                    tag = "%s-%g-%d-%s" % (scene[8:-5], fps, seed, "dip" if hidden else "control")
                    meas = os.path.join(out, tag + ".csv")
                    spec = "bed_dip:depth=%g,x0=%g,y0=%g,sigma=0.12" % (depth, x0, y0)
                    synth = [a.carom, "synth", os.path.join(ROOT, "scenes", scene), "--noise", "0.001", "--fps",
                             str(fps), "--seed", str(seed), "-o", meas]
                    if hidden:
                        synth += ["--effect", spec]
                    if run(synth).returncode != 0:
                        rows.append(("dip" if hidden else "control", tag, "synth failed"))
                        continue
                    rep = os.path.join(out, tag)
                    sys.stderr.write("diagnose %s\n" % tag)
                    p = run([a.carom, "diagnose", os.path.join(ROOT, "scenes", scene), meas, "--report", rep, "-q",
                             "--jobs", "1"] + only)
                    if p.returncode != 0:
                        rows.append(("dip" if hidden else "control", tag, "diagnose failed"))
                        continue
                    if hidden:
                        res, _ = judge(os.path.join(rep, "report.json"), x0, y0, depth)
                    else:
                        j = json.load(open(os.path.join(rep, "report.json")))
                        res = ("false: " if "bed_dip" in j["chosen"] else "pass: ") + j["verdict"]
                    rows.append(("dip" if hidden else "control", tag, res))
                    print("%-40s %s" % (tag, res), flush=True)
    for k in range(a.datasets):
        x0, y0, depth = 0.95, 0.50, 0.0015
        d = os.path.join(out, "dataset-%d" % (k + 1))
        spec = "bed_dip:depth=%g,x0=%g,y0=%g,sigma=0.12" % (depth, x0, y0)
        p = run([a.carom, "synth", os.path.join(ROOT, "scenes", "han2005_three_cushion.json"), "--dataset", d,
                 "--shots", str(a.shots), "--seed", str(k + 1), "--fps", "120", "--noise", "0.001", "--speed",
                 "1.0,2.5", "--effect", spec])
        if p.returncode != 0:
            rows.append(("dataset", d, "synth failed"))
            continue
        sys.stderr.write("diagnose --dataset %s\n" % d)
        p = run([a.carom, "diagnose", "--dataset", d, "--report", d + "-report", "-q", "--folds", "0"] + only)
        if p.returncode != 0:
            rows.append(("dataset", d, "diagnose failed"))
            continue
        res, _ = judge(os.path.join(d + "-report", "report.json"), x0, y0, depth)
        rows.append(("dataset", "dataset-%d (%d shots)" % (k + 1, a.shots), res))
        print("%-40s %s" % (rows[-1][1], res), flush=True)
    print()
    print("| runs | hits | named elsewhere or off | missed |")
    print("|---|---|---|---|")
    for kind in ("dip", "dataset"):
        rs = [r for r in rows if r[0] == kind]
        if rs:
            print("| %s: %d | %d | %d | %d |" % (kind, len(rs), sum(r[2].startswith("hit") for r in rs),
                                              sum(r[2].startswith("off") for r in rs),
                                              sum(not r[2].startswith(("hit", "off")) for r in rs)))
    cs = [r for r in rows if r[0] == "control"]
    if cs:
        print("| control: %d | %d pass | %d name bed_dip | |" % (len(cs), sum(r[2].startswith("pass") for r in cs),
                                                              sum(r[2].startswith("false") for r in cs)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
