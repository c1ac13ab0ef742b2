#!/usr/bin/env python3
"""The error ladder on a dataset of real shots (docs/real-data.md).

  scripts/real3c_ladder.py BUILD/carom ../shared/data/real3c OUT_DIR [--candidates a,b,...] [--rungs 3]

Rung 0 fits every shot's initial state with the scene's physics (`carom fit --dataset DIR
--params none`). Each further rung tries every remaining candidate with the physics of the rungs
before held (`--physics` of the last rung's fit.json) and the candidate's parameters shared by all
shots (each shot keeps its own strike), and adds the one that lowers the BIC most, if by more than
10. One or two parameters are fitted by a profile over a grid with every strike refitted at each
point (docs/diagnosis.md). The ladder is coordinate-wise: earlier rungs' parameters are held.

Then a held-out check of the last rung: its candidates are fitted on the even-numbered half of the
shots and the odd half is scored with only the initial states refitted.

Prints a Markdown table: median cue-ball RMSE per rung (the cue ball is named in shots.csv), its
quartiles, shots that beat their reference, the median over all balls, the BIC; and draws
OUT_DIR/ladder_cdf.svg, the cumulative share of shots against cue-ball RMSE for every rung.
"""
import csv
import json
import os
import statistics
import subprocess
import sys

CANDIDATES = ["rail_constant", "mathavan2010", "ball_friction_constant", "ball_friction_alciatore",
              "mu_cloth", "M_R", "M_z", "e_ball", "eps"]
SAME_RULE = [{"rail_constant", "mathavan2010"}, {"ball_friction_constant", "ball_friction_alciatore"}]


def run_fit(carom, data, out, params, physics=None, shots=None):
    cmd = [carom, "fit", "--dataset", data, "--params", params, "--out", out, "-q"]
    if physics:
        cmd += ["--physics", physics]
    if shots:
        cmd += ["--shots", ",".join(shots)]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"real3c_ladder: {' '.join(cmd)}: {p.stderr.strip()}")
    with open(os.path.join(out, "fit.json")) as f:
        return json.load(f)


def cue_values(fit, ref):
    return [v["balls"][ref[s]["cue_ball"]]["rmse_m"] * 100 for s, v in fit["shots"].items()]


def summary(fit, ref):
    cue = cue_values(fit, ref)
    allb = [v["rmse_m"] * 100 for v in fit["shots"].values()]
    beats = sum(r < float(ref[s]["reference_cue_rmse_cm"]) for s, r in zip(fit["shots"], cue))
    q = statistics.quantiles(cue, n=4)
    return {"n": len(cue), "cue": statistics.median(cue), "q1": q[0], "q3": q[2], "all": statistics.median(allb),
            "beats": beats, "bic": fit["bic"]}


def cdf_svg(path, series, ref):
    """Cumulative share of shots against cue-ball RMSE, one line per rung and the reference."""
    W, H, L, B, T, R = 640, 380, 60, 50, 20, 20
    xmax = 60.0

    def X(v):
        return L + (W - L - R) * min(v, xmax) / xmax

    def Y(f):
        return H - B - (H - B - T) * f

    colors = ["#555555", "#0072b2", "#d55e00", "#009e73", "#cc79a7"]
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="DejaVu Sans" font-size="12">',
           f'<rect width="{W}" height="{H}" fill="white"/>']
    for v in range(0, int(xmax) + 1, 10):
        out.append(f'<line x1="{X(v)}" y1="{Y(0)}" x2="{X(v)}" y2="{Y(1)}" stroke="#e5e5e5"/>')
        out.append(f'<text x="{X(v)}" y="{Y(0) + 16}" text-anchor="middle">{v}</text>')
    for f in (0, 0.25, 0.5, 0.75, 1.0):
        out.append(f'<line x1="{X(0)}" y1="{Y(f)}" x2="{X(xmax)}" y2="{Y(f)}" stroke="#e5e5e5"/>')
        out.append(f'<text x="{X(0) - 6}" y="{Y(f) + 4}" text-anchor="end">{f:g}</text>')
    out.append(f'<text x="{(L + W - R) / 2}" y="{H - 12}" text-anchor="middle">cue-ball RMSE per shot (cm)</text>')
    out.append(f'<text x="14" y="{(T + H - B) / 2}" transform="rotate(-90 14 {(T + H - B) / 2})" '
               f'text-anchor="middle">share of shots</text>')
    allseries = series + [("reference (source project)", ref)]
    for k, (name, values) in enumerate(allseries):
        v = sorted(values)
        pts = " ".join(f"{X(x):.1f},{Y((i + 1) / len(v)):.1f}" for i, x in enumerate(v))
        dash = ' stroke-dasharray="5,4"' if k == len(allseries) - 1 else ""
        c = colors[k % len(colors)] if k < len(allseries) - 1 else "#999999"
        out.append(f'<polyline points="{pts}" fill="none" stroke="{c}" stroke-width="2"{dash}/>')
        out.append(f'<line x1="{W - R - 200}" y1="{T + 150 + 16 * k}" x2="{W - R - 180}" y2="{T + 150 + 16 * k}" '
                   f'stroke="{c}" stroke-width="2"{dash}/>')
        out.append(f'<text x="{W - R - 175}" y="{T + 154 + 16 * k}">{name} (median {statistics.median(v):.1f})</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    opts = dict(zip(sys.argv[1:], sys.argv[2:]))
    values = {opts.get("--candidates"), opts.get("--rungs")}
    args = [a for a in sys.argv[1:] if not a.startswith("--") and a not in values]
    if len(args) < 3:
        sys.exit(__doc__)
    carom, data, out = args[0], args[1], args[2]
    cands = opts.get("--candidates", ",".join(CANDIDATES)).split(",")
    max_rungs = int(opts.get("--rungs", "3"))
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(data, "shots.csv")) as f:
        ref = {r["shot"]: r for r in csv.DictReader(f)}

    rows, curves = [], []
    fit0 = run_fit(carom, data, os.path.join(out, "rung0"), "none")
    rows.append(("baseline", {}, summary(fit0, ref)))
    curves.append(("baseline", cue_values(fit0, ref)))
    print(f"rung 0: median cue-ball RMSE {rows[-1][2]['cue']:.1f} cm", file=sys.stderr)
    chosen, physics, bic = [], None, fit0["bic"]
    for rung in range(1, max_rungs + 1):
        best = None
        for c in cands:
            if c in chosen or any(c in g and g & set(chosen) for g in SAME_RULE):
                continue
            d = os.path.join(out, f"rung{rung}_{c}")
            fit = run_fit(carom, data, d, c, physics)
            s = summary(fit, ref)
            print(f"rung {rung}: {c}: cue {s['cue']:.1f} cm, dBIC {fit['bic'] - bic:+.0f}", file=sys.stderr)
            if best is None or fit["bic"] < best[1]["bic"]:
                best = (c, fit, d, s)
        if best is None or best[1]["bic"] > bic - 10:
            break
        c, fit, d, s = best
        chosen.append(c)
        physics = os.path.join(d, "fit.json")
        bic = fit["bic"]
        rows.append(("+" + c, {k: v["value"] for k, v in fit["params"].items()}, s))
        curves.append(("+" + c, cue_values(fit, ref)))

    print("| rung | fitted (shared) | median cue-ball RMSE | quartiles | beat their reference | median, all balls | BIC |")
    print("|---|---|---|---|---|---|---|")
    for name, params, s in rows:
        ps = ", ".join(f"{k} = {v:.4g}" for k, v in params.items()) or "-"
        print(f"| {name} | {ps} | {s['cue']:.1f} cm | {s['q1']:.1f} / {s['q3']:.1f} cm | {s['beats']} of {s['n']} "
              f"| {s['all']:.1f} cm | {s['bic']:.0f} |")

    cdf_svg(os.path.join(out, "ladder_cdf.svg"), curves,
            [float(ref[s]["reference_cue_rmse_cm"]) for s in fit0["shots"]])
    print(f"\nfigure: {os.path.join(out, 'ladder_cdf.svg')}")

    # held out: the chosen candidates fitted on the even half, the odd half scored
    if chosen:
        shots = sorted(ref)
        train, test = shots[0::2], shots[1::2]
        phys = None
        for k, c in enumerate(chosen):
            fit = run_fit(carom, data, os.path.join(out, f"train{k}_{c}"), c, phys, train)
            phys = os.path.join(out, f"train{k}_{c}", "fit.json")
        held = run_fit(carom, data, os.path.join(out, "heldout"), "none", phys, test)
        base = run_fit(carom, data, os.path.join(out, "heldout_baseline"), "none", None, test)
        sh, sb = summary(held, ref), summary(base, ref)
        print(f"\nheld out ({len(test)} odd-numbered shots, physics fitted on the {len(train)} others): median "
              f"cue-ball RMSE {sb['cue']:.1f} cm with the baseline, {sh['cue']:.1f} cm with "
              f"{'+'.join(chosen)}; {sh['beats']} of {sh['n']} beat their reference")


if __name__ == "__main__":
    main()
