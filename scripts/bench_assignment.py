#!/usr/bin/python3
"""Compare swarmnav's assignment solver with scipy.optimize.linear_sum_assignment.

Rebuilds the seeded Euclidean instances of bench/assignment_bench.cpp bit for bit (splitmix64,
points (1000 u, 1000 u) m, rows then columns, cost sqrt(dn*dn + de*de)), times scipy on them and
runs `assignment_bench --solve N M SEED R` on the same instances in the same run (that times only
the solve), checks that both optimal costs agree, and prints a Markdown table. With --write-docs
it replaces the `## Assignment solver` section of docs/PERFORMANCE.md with the table.

Runs with the Debian interpreter (/usr/bin/python3, python3-scipy):
    scripts/bench_assignment.py --bench build/bin/assignment_bench --write-docs
"""
import argparse
import datetime
import json
import os
import platform
import re
import subprocess
import sys
import time

import numpy as np
import scipy
from scipy.optimize import linear_sum_assignment

SIZES = [(100, 111), (1000, 1011), (2000, 2011)]
SQUARE = 1000.0  # m
GOLDEN = np.uint64(0x9E3779B97F4A7C15)
SECTION = "## Assignment solver"


def splitmix64_uniform(seed, count):
    """count uniforms in [0, 1) from splitmix64 seeded with seed (same stream as the C++ bench)."""
    with np.errstate(over="ignore"):
        k = np.arange(1, count + 1, dtype=np.uint64)
        z = np.uint64(seed) + k * GOLDEN
        z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        z = z ^ (z >> np.uint64(31))
    return (z >> np.uint64(11)).astype(np.float64) * 2.0**-53


def euclidean_instance(n, m, seed):
    u = splitmix64_uniform(seed, 2 * (n + m))
    north = SQUARE * u[0::2]
    east = SQUARE * u[1::2]
    dn = north[:n, None] - north[None, n:]
    de = east[:n, None] - east[None, n:]
    return np.sqrt(dn * dn + de * de)


def time_scipy(c, repeats):
    """Optimal cost, best wall time, best thread CPU time (s) of linear_sum_assignment on c."""
    wall, cpu = [], []
    cost = None
    for _ in range(repeats):
        c0 = time.thread_time()
        t0 = time.perf_counter()
        rows, cols = linear_sum_assignment(c)
        t1 = time.perf_counter()
        c1 = time.thread_time()
        wall.append(t1 - t0)
        cpu.append(c1 - c0)
        cost = float(c[rows, cols].sum())
    return cost, min(wall), min(cpu)


def time_ours(bench, n, m, seed, repeats, mode="--solve"):
    out = subprocess.run([bench, mode, str(n), str(m), str(seed), str(repeats)], check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out)


def slot_benchmarks(bench):
    """CPU time (us) of the Google Benchmarks of the slot assignment (4.12) and formation."""
    out = subprocess.run([bench, "--benchmark_filter=AssignSlots|MakeFormation", "--benchmark_format=json",
                          "--benchmark_repetitions=3", "--benchmark_report_aggregates_only=true"],
                         check=True, capture_output=True, text=True).stdout
    rows = []
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3}[b["time_unit"]]
        rows.append((b["run_name"], b["cpu_time"] * scale, b["real_time"] * scale))
    return rows


NOTES = """
Design (agent/src/assignment.cpp): rows are added one at a time by a Jonker-Volgenant shortest
augmenting path on the reduced costs; each scanned row is one branch-free sweep over its
contiguous cost row (relax every column, track the least distance) and the columns at the least
distance are collected only when they are needed. Settled columns get v = -inf during a search so
the sweep needs no test to skip them. The sweep uses AVX2 when the CPU has it (run-time choice);
the scalar path gives bit-identical results (checked by a unit test). No allocation inside the
searches (O(m) workspace allocated once per solve).

Tried and dropped: the JV augmenting row reduction before the searches (one capped pass). Measured
(thread CPU, same machine, 2026-12-12): Euclidean 1000 x 1011 11.6 ms without, 12.5 ms with;
slot problem N = 200 (199 x 210) 0.71 ms without, 0.77 ms with; it only helped on uniform random
costs (1000 x 1011: 9.5 ms without, 7.3 ms with), which are not our use case.
"""


def replace_section(path, body):
    text = open(path).read() if os.path.exists(path) else "# Performance\n"
    block = SECTION + "\n" + body.rstrip("\n") + "\n"
    pattern = re.compile(r"^" + re.escape(SECTION) + r"\n.*?(?=^## |\Z)", re.S | re.M)
    if pattern.search(text):
        text = pattern.sub(lambda _: block + "\n", text, count=1)
    else:
        text = text.rstrip("\n") + "\n\n" + block
    with open(path, "w") as f:
        f.write(text.rstrip("\n") + "\n")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(here)
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bench", default=os.path.join(root, "build", "bin", "assignment_bench"),
                    help="path of the assignment_bench executable")
    ap.add_argument("--seed", type=int, default=42, help="instance seed (default 42)")
    ap.add_argument("--repeats", type=int, default=7, help="timed solves per instance; best and median kept")
    ap.add_argument("--write-docs", action="store_true", help="write the table into docs/PERFORMANCE.md")
    ap.add_argument("--docs", default=os.path.join(root, "docs", "PERFORMANCE.md"))
    args = ap.parse_args()

    rows = []
    for n, m in SIZES:
        c = euclidean_instance(n, m, args.seed)
        s_cost, s_wall, s_cpu = time_scipy(c, args.repeats)
        ours = time_ours(args.bench, n, m, args.seed, args.repeats)
        scalar = time_ours(args.bench, n, m, args.seed, args.repeats, "--solve-scalar")
        for run in (ours, scalar):
            rel = abs(run["cost"] - s_cost) / max(1.0, abs(s_cost))
            if rel > 1e-9:
                sys.exit(f"cost mismatch on {n}x{m}: ours {run['cost']!r} scipy {s_cost!r} (instances differ?)")
        rows.append((n, m, s_cost, s_cpu, s_wall, ours["best_cpu_s"], ours["best_s"], scalar["best_cpu_s"]))
        print(f"{n}x{m}: scipy cpu {s_cpu * 1e3:.3f} ms, ours cpu {ours['best_cpu_s'] * 1e3:.3f} ms, "
              f"ratio {ours['best_cpu_s'] / s_cpu:.3f}", file=sys.stderr)

    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    lines = [
        "",
        "`scripts/bench_assignment.py` (run " + datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
        + f", {cpu}, {os.cpu_count()} cores shared with other jobs, load average {os.getloadavg()[0]:.1f},"
        + f" scipy {scipy.__version__}, numpy {np.__version__}).",
        f"Seeded Euclidean instances (seed {args.seed}, points uniform in a {SQUARE:.0f} m square, rows = agents,",
        "columns = slots), identical bit for bit in both solvers; both optimal costs agree to 1e-9.",
        f"Time of the solve only (no matrix building, no Python overhead on our side), best of {args.repeats},",
        "as thread CPU time (robust to the other jobs on the shared cores) and as wall time;",
        "ratio = ours / scipy. The runs alternate per instance within one invocation. `scalar` is our",
        "solver forced onto its portable sweeps (what a CPU without AVX2 runs; same results bit for bit).",
        "",
        "| instance | optimal cost (m) | scipy CPU | swarmnav CPU | ratio CPU | scipy wall | swarmnav wall | ratio wall "
        "| swarmnav scalar CPU | ratio scalar CPU |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for n, m, cost, s_cpu, s_wall, o_cpu, o_wall, sc_cpu in rows:
        lines.append(f"| {n} x {m} | {cost:.3f} | {s_cpu * 1e3:.3f} ms | {o_cpu * 1e3:.3f} ms | {o_cpu / s_cpu:.2f} | "
                     f"{s_wall * 1e3:.3f} ms | {o_wall * 1e3:.3f} ms | {o_wall / s_wall:.2f} | "
                     f"{sc_cpu * 1e3:.3f} ms | {sc_cpu / s_cpu:.2f} |")
    slots = slot_benchmarks(args.bench)
    lines += [
        "",
        "Slot assignment (4.12) as a follower runs it every Ts: build the rounded cost matrix for the whole",
        "map and solve it (`BM_AssignSlots/N`: N - 1 followers uniform in a square of half-side",
        "d_r (rho_max + 2) around the leader, d_r = 5 m, the formation's M slots), and `make_formation`.",
        "Google Benchmark, median of 3 repetitions:",
        "",
        "| benchmark | CPU | wall |",
        "| --- | ---: | ---: |",
    ]
    for name, cpu_us, wall_us in slots:
        lines.append(f"| `{name}` | {cpu_us:.1f} us | {wall_us:.1f} us |")
    body = "\n".join(lines) + "\n" + NOTES
    print(SECTION + "\n" + body)
    if args.write_docs:
        replace_section(args.docs, body)


if __name__ == "__main__":
    main()
