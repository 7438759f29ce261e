"""The cost of one `Instrument.simulate` call over 1000 tensions against the Rust benchmark
of the same work (`loading_curve_1000` of `cargo bench -p sidenotch-model --bench solve`:
a new solver, the path traced from rest, 1000 states).

    python3 crates/python/bench/simulate_overhead.py [--repeats 200] [--write results/bench.md]

The Rust figure is that benchmark's work timed inside this process
(`sidenotch._sidenotch._time_loading_curve`), alternating call by call with `simulate`, so
that both see the same machine state: on a shared two-core machine the speed drifts by
tens of per cent between runs, far more than the overhead measured. Where criterion's
estimate of the benchmark exists (target/criterion), its median is shown too. The table
gives medians; with --write it goes into that file between the markers of its "Python"
section. The exit code is 1 when the overhead exceeds 10 % on any sample.
"""

import argparse
import json
import pathlib
import statistics
import sys
import time

import numpy as np

import sidenotch
from sidenotch import _sidenotch as native

ROOT = pathlib.Path(__file__).resolve().parents[3]
FORCES = 1000
LARGEST = {"sample-1": 2.0, "sample-2": 1.2, "sample-3": 4.0, "sample-4": 4.0}
BEGIN, END = "<!-- python-overhead:begin -->", "<!-- python-overhead:end -->"


def criterion_median_ns(sample: str):
    p = ROOT / "target" / "criterion" / f"model_{sample}" / "loading_curve_1000" / "new" / "estimates.json"
    if not p.is_file():
        return None
    return json.loads(p.read_text())["median"]["point_estimate"]


def medians_ns(inst, forces, repeats):
    """(Rust, Python) medians [ns] of `repeats` alternating calls."""
    inst.simulate(forces)  # warm up
    rust, py = [], []
    for _ in range(repeats):
        rust.append(native._time_loading_curve(inst._native, forces))
        t = time.perf_counter_ns()
        inst.simulate(forces)
        py.append(time.perf_counter_ns() - t)
    return statistics.median(rust), statistics.median(py)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=200)
    ap.add_argument("--write", type=pathlib.Path, help="markdown file to put the table into")
    a = ap.parse_args()
    lines = [
        "| sample | Rust `loading_curve_1000`, same process | Python `simulate` (1000 forces, NumPy arrays) | overhead | criterion's median (other run) |",
        "|---|---|---|---|---|",
    ]
    worst = 0.0
    for name in sidenotch.SAMPLES:
        inst = sidenotch.Instrument.sample(name)
        forces = np.array([LARGEST[name] * k / (FORCES - 1) for k in range(FORCES)])
        rust, py = medians_ns(inst, forces, a.repeats)
        over = py / rust - 1.0
        worst = max(worst, over)
        crit = criterion_median_ns(name)
        crit = "n/a" if crit is None else f"{crit / 1e6:.2f} ms"
        lines.append(f"| {name} | {rust / 1e6:.2f} ms | {py / 1e6:.2f} ms | {over * 100:+.1f} % | {crit} |")
    table = "\n".join(lines)
    print(table)
    if a.write:
        text = a.write.read_text()
        block = f"{BEGIN}\n{table}\n{END}"
        if BEGIN in text and END in text:
            head, rest = text.split(BEGIN, 1)
            text = head + block + rest.split(END, 1)[1]
        else:
            text = text.rstrip("\n") + "\n\n## Python: one `simulate` call\n\n" + block + "\n"
        a.write.write_text(text)
    return 0 if worst <= 0.10 else 1


if __name__ == "__main__":
    sys.exit(main())
