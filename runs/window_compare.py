#!/usr/bin/env python3
"""Two runs of one apparatus over the same window of coupled time, as a
markdown table: each time-series quantity's mean over the window in
either run, their difference, and the difference in units of the first
run's scatter between its windows of the same width over its statistics
(the standard deviation of those windows' means).

    python3 runs/window_compare.py REF_SUMMARY REF_SERIES OTHER_SERIES START END [REF_LABEL OTHER_LABEL]

REF_SUMMARY and REF_SERIES are the reference run's `summary.json` and
`timeseries.csv` (either may be `.gz`; the summary gives its statistics'
span), OTHER_SERIES the other run's time series; the window is
(START, END] s of coupled time.
"""

import csv
import gzip
import json
import statistics
import sys


def opened(path):
    return gzip.open(path, "rt") if path.endswith(".gz") else open(path)


def series(path):
    table = list(csv.reader(opened(path)))
    col = {name: i for i, name in enumerate(table[0])}
    return col, [[float(x) for x in r] for r in table[1:] if r]


def mean(col, rows, name, a, b):
    v = [r[col[name]] for r in rows if a < r[col["time_s"]] <= b + 1e-12]
    if not v:
        sys.exit(f"no rows of {name} in ({a}, {b}]")
    return sum(v) / len(v)


def main():
    if len(sys.argv) < 6:
        sys.exit(__doc__)
    ref = json.load(opened(sys.argv[1]))
    rc, rr = series(sys.argv[2])
    oc, orows = series(sys.argv[3])
    a, b = float(sys.argv[4]), float(sys.argv[5])
    labels = sys.argv[6:8] if len(sys.argv) >= 8 else ["reference", "other"]
    width = b - a
    s0 = ref["coupled_time_s"] - ref["statistics_time_s"]
    s1 = ref["coupled_time_s"]
    n = int(round((s1 - s0) / width))
    print(
        f"| quantity, mean over {a:g}-{b:g} s | {labels[0]} | {labels[1]} | difference | "
        f"{labels[0]}'s scatter (sd of its {n} windows of {width:g} s) | difference / scatter |"
    )
    print("|---|---:|---:|---:|---:|---:|")
    for label, name, fmt in [
        ("tube solids flux (kg/s)", "tube_flux_kg_s", "{:.4f}"),
        ("bed height, 95th percentile (m)", "bed_height_m", "{:.4f}"),
        ("pressure drop / weight", "dp_over_weight", "{:.3f}"),
        ("particles in the tube", "in_tube", "{:.0f}"),
        ("mean axial velocity in the tube (m/s)", "tube_vz_m_s", "{:.3f}"),
        ("particles in the spray zone", "in_spray_zone", "{:.1f}"),
        ("mean speed in the spray zone (m/s)", "spray_zone_speed_m_s", "{:.3f}"),
    ]:
        windows = [mean(rc, rr, name, s0 + i * width, s0 + (i + 1) * width) for i in range(n)]
        sd = statistics.stdev(windows)
        x, y = mean(rc, rr, name, a, b), mean(oc, orows, name, a, b)
        print(
            f"| {label} | {fmt.format(x)} | {fmt.format(y)} | {fmt.format(y - x)} | "
            f"{fmt.format(sd)} | {(y - x) / sd:+.2f} |"
        )


if __name__ == "__main__":
    main()
