#!/usr/bin/env python3
"""Speed of carom from Python against the C++ loop, in the same run.

N simulations (default 10 000) of the bundled three-cushion scene (scenes/han2005_three_cushion.json):
  - C++: build/physics_bench's BM_ThreeCushionShotWithPaths (Google Benchmark, the exact
    evolver with every segment recorded, as a Python simulation keeps them);
  - Python, one call each: carom.simulate(scene) in a loop;
  - Python, one call: carom.simulate_many([scene] * N, jobs=1), and with every core.
Prints the time per shot and the Python overhead per shot as a share of the C++ time.

    PYTHONPATH=build/python python3 bench/python_bench.py [--shots N] [--build build] [--json out.json]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def cpp_times(build: Path) -> dict:
    """Per shot (s), wall and CPU, of the C++ loops (the median of 3 repetitions): the shot alone
    (BM_ThreeCushionShotWithPaths, memory reused) and 10 000 shots kept (BM_ThreeCushionShotsKept)."""
    exe = build / "physics_bench"
    if not exe.exists():
        sys.exit(f"python_bench: {exe} is not built (cmake --build {build} --target physics_bench)")
    out = subprocess.run([str(exe), "--benchmark_filter=BM_ThreeCushionShot(WithPaths|sKept)$",
                          "--benchmark_format=json", "--benchmark_repetitions=3"],
                         capture_output=True, text=True, check=True).stdout
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
    res = {}
    for name, per in (("BM_ThreeCushionShotWithPaths", 1), ("BM_ThreeCushionShotsKept", 10000)):
        runs = [b for b in json.loads(out)["benchmarks"] if b.get("run_type") == "iteration" and b["name"] == name]
        res[name] = {k: statistics.median(b[k] * scale[b["time_unit"]] for b in runs) / per
                     for k in ("real_time", "cpu_time")}
    return res


def best(fn, repeats: int) -> tuple[float, float]:
    """The fastest of `repeats` runs: (wall, CPU of this process) seconds."""
    walls, cpus = [], []
    for _ in range(repeats):
        w0, c0 = time.perf_counter(), time.process_time()
        fn()
        walls.append(time.perf_counter() - w0)
        cpus.append(time.process_time() - c0)
    return min(walls), min(cpus)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--shots", type=int, default=10000)
    ap.add_argument("--build", type=Path, default=ROOT / "build")
    ap.add_argument("--repeats", type=int, default=3, help="runs of each Python loop (the fastest counts)")
    ap.add_argument("--json", type=Path, help="write the numbers here too")
    a = ap.parse_args()

    import carom

    scene = carom.Scene.load(ROOT / "scenes" / "han2005_three_cushion.json")
    n = a.shots
    scenes = [scene] * n
    carom.simulate_many(scenes[:100], jobs=1)  # warm up

    before = cpp_times(a.build)
    one = best(lambda: [carom.simulate(scene) for _ in range(n)], a.repeats)
    many = best(lambda: carom.simulate_many(scenes, jobs=1), a.repeats)
    jobs = carom._carom.hardware_jobs()
    many_all = best(lambda: carom.simulate_many(scenes, jobs=jobs), a.repeats)
    after = cpp_times(a.build)
    # the quieter of the two C++ runs
    cpp = {k: {t: min(before[k][t], after[k][t]) for t in ("real_time", "cpu_time")} for k in before}
    loop, kept = cpp["BM_ThreeCushionShotWithPaths"], cpp["BM_ThreeCushionShotsKept"]

    def pct(py, ref):
        return (py - ref) / ref * 100

    res = {"shots": n, "jobs_all": jobs, "cpp_loop_us": {k: v * 1e6 for k, v in loop.items()},
           "cpp_kept_us": {k: v * 1e6 for k, v in kept.items()}}
    print(f"{n} shots of scenes/han2005_three_cushion.json ({os.cpu_count()} cores); us per shot, wall / CPU")
    print(f"  C++ loop, one shot at a time (BM_ThreeCushionShotWithPaths)  {loop['real_time'] * 1e6:7.2f} / "
          f"{loop['cpu_time'] * 1e6:6.2f}")
    print(f"  C++ loop, 10 000 shots kept (BM_ThreeCushionShotsKept)       {kept['real_time'] * 1e6:7.2f} / "
          f"{kept['cpu_time'] * 1e6:6.2f}")
    for label, key, (w, c) in (("carom.simulate, one call each", "one_call_each", one),
                               ("carom.simulate_many(jobs=1)", "simulate_many", many)):
        w, c = w / n, c / n
        res[key] = {"wall_us": w * 1e6, "cpu_us": c * 1e6,
                    "overhead_vs_loop_wall_pct": pct(w, loop["real_time"]), "overhead_vs_loop_cpu_pct": pct(c, loop["cpu_time"]),
                    "overhead_vs_kept_wall_pct": pct(w, kept["real_time"]), "overhead_vs_kept_cpu_pct": pct(c, kept["cpu_time"])}
        print(f"  Python, {label:40s}     {w * 1e6:7.2f} / {c * 1e6:6.2f}   overhead vs the loop "
              f"{pct(w, loop['real_time']):+5.1f} % / {pct(c, loop['cpu_time']):+5.1f} %, vs kept "
              f"{pct(w, kept['real_time']):+5.1f} % / {pct(c, kept['cpu_time']):+5.1f} %")
    res["simulate_many_all_jobs_wall_us"] = many_all[0] / n * 1e6
    print(f"  Python, carom.simulate_many(jobs={jobs}) {'':30s}{many_all[0] / n * 1e6:7.2f} (wall)")
    if a.json:
        a.json.write_text(json.dumps(res, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
