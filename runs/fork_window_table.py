#!/usr/bin/env python3
"""Windows forked from a coarse-grained run's checkpoint against the full
run, as a markdown table: the flows (time-series means over the window)
and the pass through the spray zone (quantiles of the passes that ended
in the window).

    python3 runs/fork_window_table.py FULL_SUMMARY FULL_SERIES PREFIX_PASSES START END LABEL FORK [LABEL FORK ...]

FULL_SUMMARY and FULL_SERIES are the full run's `summary.json` and
`timeseries.csv` (either may be `.gz`): its column is the means over its
statistics and its summary's pass quantiles. PREFIX_PASSES is the forked
run's `pass_durations.csv` at the checkpoint the forks start from: a fork
keeps its run's statistics, so its own `pass_durations.csv` begins with
these rows, and the window's passes are the rows after them (checked).
Each FORK is a prefix of `FORK.summary.json`, `FORK_timeseries.csv.gz`
and `FORK_pass_durations.csv.gz`; its column is the means over
(START, END] s and the window's passes. Counts of parcels are multiplied
by k^3 to count real particles.
"""

import csv
import gzip
import json
import os
import sys


def opened(path):
    if path.endswith(".gz"):
        return gzip.open(path, "rt")
    if os.path.exists(path):
        return open(path)
    return gzip.open(path + ".gz", "rt")


def series(path):
    table = list(csv.reader(opened(path)))
    head = table[0]
    return {name: i for i, name in enumerate(head)}, [[float(x) for x in r] for r in table[1:] if r]


def mean(col, rows, name, a, b, scale=1.0):
    v = [r[col[name]] for r in rows if a < r[col["time_s"]] <= b + 1e-12]
    return scale * sum(v) / len(v)


def passes(path):
    return [float(x) for x in opened(path).read().split()[1:]]


def quantile(sorted_values, p):
    """The summary's convention: the value at index floor(p (n - 1))."""
    return sorted_values[int(p * (len(sorted_values) - 1))]


def main():
    if len(sys.argv) < 8 or (len(sys.argv) - 6) % 2 != 0:
        sys.exit(__doc__)
    full_summary, full_series, prefix_passes = sys.argv[1:4]
    start, end = float(sys.argv[4]), float(sys.argv[5])
    forks = list(zip(sys.argv[6::2], sys.argv[7::2]))
    full = json.load(opened(full_summary))
    fcol, frows = series(full_series)
    f0 = full["coupled_time_s"] - full["statistics_time_s"]
    f1 = full["coupled_time_s"]
    prefix = passes(prefix_passes)
    names = [
        ("tube solids flux (kg/s)", "tube_flux_kg_s", False, "{:.3f}"),
        ("mean axial velocity in the tube (m/s)", "tube_vz_m_s", False, "{:.2f}"),
        ("real particles in the tube", "in_tube", True, "{:.0f}"),
        ("bed height, 95th percentile (m)", "bed_height_m", False, "{:.3f}"),
        ("pressure drop / weight", "dp_over_weight", False, "{:.3f}"),
        ("mean speed in the spray zone (m/s)", "spray_zone_speed_m_s", False, "{:.2f}"),
        ("real particles in the spray zone", "in_spray_zone", True, "{:.0f}"),
    ]
    head = f"| quantity | full run (k = 1), {f0:g}-{f1:g} s |"
    cols = []
    for label, fork in forks:
        s = json.load(opened(fork + ".summary.json"))
        k = s.get("coarse_grain", 1.0)
        col, rows = series(fork + "_timeseries.csv.gz")
        p = passes(fork + "_pass_durations.csv.gz")
        if p[: len(prefix)] != prefix:
            sys.exit(f"{fork}: its passes do not begin with PREFIX_PASSES")
        window = sorted(p[len(prefix):])
        cols.append((k, col, rows, window))
        head += f" {label}, {start:g}-{end:g} s |"
    print(head)
    print("|---|" + "---:|" * (1 + len(forks)))
    for label, name, count, fmt in names:
        row = f"| {label} | {fmt.format(mean(fcol, frows, name, f0, f1))} |"
        for k, col, rows, _ in cols:
            row += f" {fmt.format(mean(col, rows, name, start, end, k**3 if count else 1.0))} |"
        print(row)
    q = full["pass_duration_p10_p50_p90_s"]
    row = f"| pass time 10 / 50 / 90 % (ms) | {1e3 * q[0]:.1f} / {1e3 * q[1]:.1f} / {1e3 * q[2]:.1f} |"
    for _, _, _, w in cols:
        row += f" {1e3 * quantile(w, 0.1):.1f} / {1e3 * quantile(w, 0.5):.1f} / {1e3 * quantile(w, 0.9):.1f} |"
    print(row)
    row = "| passes ended (parcels in a fork) | - |"
    for _, _, _, w in cols:
        row += f" {len(w)} |"
    print(row)


if __name__ == "__main__":
    main()
