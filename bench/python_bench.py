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


def cpp_time(build: Path, repetitions: int) -> float:
    """Seconds per shot of the C++ loop (the median of the repetitions)."""
    exe = build / "physics_bench"
    if not exe.exists():
        sys.exit(f"python_bench: {exe} is not built (cmake --build {build} --target physics_bench)")
    out = subprocess.run([str(exe), "--benchmark_filter=BM_ThreeCushionShotWithPaths$", "--benchmark_format=json",
                          f"--benchmark_repetitions={repetitions}", "--benchmark_min_time=0.5"],
                         capture_output=True, text=True, check=True).stdout
    runs = [b for b in json.loads(out)["benchmarks"] if b.get("run_type") == "iteration"]
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
    return statistics.median(b["real_time"] * scale[b["time_unit"]] for b in runs)


def best(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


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

    cpp_before = cpp_time(a.build, 3)
    one = best(lambda: [carom.simulate(scene) for _ in range(n)], a.repeats) / n
    many = best(lambda: carom.simulate_many(scenes, jobs=1), a.repeats) / n
    jobs = carom._carom.hardware_jobs()
    many_all = best(lambda: carom.simulate_many(scenes, jobs=jobs), a.repeats) / n
    cpp_after = cpp_time(a.build, 3)
    cpp = min(cpp_before, cpp_after)  # the quieter of the two C++ runs

    res = {
        "shots": n,
        "cpp_us_per_shot": cpp * 1e6,
        "cpp_us_per_shot_runs": [cpp_before * 1e6, cpp_after * 1e6],
        "python_one_call_each_us_per_shot": one * 1e6,
        "python_simulate_many_jobs1_us_per_shot": many * 1e6,
        "python_simulate_many_jobs_all_us_per_shot": many_all * 1e6,
        "jobs_all": jobs,
        "overhead_one_call_each_percent": (one - cpp) / cpp * 100,
        "overhead_simulate_many_percent": (many - cpp) / cpp * 100,
    }
    print(f"{n} shots of scenes/han2005_three_cushion.json ({os.cpu_count()} cores)")
    print(f"  C++ loop (physics_bench BM_ThreeCushionShotWithPaths) {cpp * 1e6:8.2f} us/shot "
          f"(runs before/after: {cpp_before * 1e6:.2f}, {cpp_after * 1e6:.2f})")
    print(f"  Python, carom.simulate one call each         {one * 1e6:8.2f} us/shot  "
          f"overhead {res['overhead_one_call_each_percent']:+.1f} %")
    print(f"  Python, carom.simulate_many(jobs=1)          {many * 1e6:8.2f} us/shot  "
          f"overhead {res['overhead_simulate_many_percent']:+.1f} %")
    print(f"  Python, carom.simulate_many(jobs={jobs})          {many_all * 1e6:8.2f} us/shot (wall time)")
    if a.json:
        a.json.write_text(json.dumps(res, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
