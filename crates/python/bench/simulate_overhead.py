"""The cost of one `Instrument.simulate` call over 1000 tensions against the Rust benchmark
of the same work (`cargo bench -p sidenotch-model --bench solve`, `loading_curve_1000`:
a new solver, the path traced from rest, 1000 states).

Run the Rust benchmark first, on the same machine, then:

    python3 crates/python/bench/simulate_overhead.py [--write results/bench.md]

It prints a table (median of repeated calls, and the Rust median from criterion's
estimates in target/criterion) and, with --write, puts it into that file between the
markers of its "Python" section.
"""

import argparse
import json
import pathlib
import statistics
import sys
import time

import numpy as np

import sidenotch

ROOT = pathlib.Path(__file__).resolve().parents[3]
FORCES = 1000
BEGIN, END = "<!-- python-overhead:begin -->", "<!-- python-overhead:end -->"


def rust_median_ns(sample: str):
    p = ROOT / "target" / "criterion" / f"model_{sample}" / "loading_curve_1000" / "new" / "estimates.json"
    if not p.is_file():
        return None
    return json.loads(p.read_text())["median"]["point_estimate"]


def python_median_ns(inst, forces, repeats):
    inst.simulate(forces)  # warm up
    times = []
    for _ in range(repeats):
        t = time.perf_counter_ns()
        inst.simulate(forces)
        times.append(time.perf_counter_ns() - t)
    return statistics.median(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=60)
    ap.add_argument("--write", type=pathlib.Path, help="markdown file to put the table into")
    a = ap.parse_args()
    largest = {"sample-1": 2.0, "sample-2": 1.2, "sample-3": 4.0, "sample-4": 4.0}
    lines = [
        "| sample | Rust `loading_curve_1000` | Python `simulate` (1000 forces, NumPy arrays) | overhead |",
        "|---|---|---|---|",
    ]
    worst = 0.0
    for name in sidenotch.SAMPLES:
        inst = sidenotch.Instrument.sample(name)
        forces = np.array([largest[name] * k / (FORCES - 1) for k in range(FORCES)])
        py = python_median_ns(inst, forces, a.repeats)
        rust = rust_median_ns(name)
        if rust is None:
            lines.append(f"| {name} | n/a (run the Rust benchmark first) | {py / 1e6:.2f} ms | n/a |")
            continue
        over = py / rust - 1.0
        worst = max(worst, over)
        lines.append(f"| {name} | {rust / 1e6:.2f} ms | {py / 1e6:.2f} ms | {over * 100:+.1f} % |")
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
