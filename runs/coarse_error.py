#!/usr/bin/env python3
"""A coarse-grained run against the full run of the same scene, as a
markdown table: each quantity of the full run (k = 1) and of the parcels,
their difference, and where the full run's time series gives one, the
full run's scatter between its windows of the statistics (the standard
deviation of the window means) and the difference in units of it.

    python3 runs/coarse_error.py FULL_SUMMARY FULL_RTD FULL_SERIES K_SUMMARY K_RTD K_SERIES [WINDOW_S]

FULL_* and K_* are the full and the coarse-grained run's `summary.json`,
`rtd.csv` and `timeseries.csv` (each may be gzip-compressed, `.gz`), as
kept in `book/src/runs/` and `runs/NAME/`. WINDOW_S defaults to 0.5. Counts of parcels (in the spray zone) are multiplied by
k^3 to count real particles. The wall times are summed over the time
series' increments of `wall_s` (which starts again at each restart of a
run continued from checkpoints: a negative increment counts 0).
"""

import csv
import gzip
import json
import math
import os
import statistics
import sys


def opened(path):
    if path.endswith(".gz"):
        return gzip.open(path, "rt")
    if os.path.exists(path):
        return open(path)
    if os.path.exists(path + ".gz"):
        return gzip.open(path + ".gz", "rt")
    sys.exit(f"no {path} or {path}.gz")


def load(summary, rtd, series):
    """A run: its summary, time-series rows and columns, RTD peak."""
    summary = json.load(opened(summary))
    table = list(csv.reader(opened(series)))
    head = table[0]
    rows = [[float(x) for x in r] for r in table[1:] if r]
    col = {name: head.index(name) for name in head}
    return summary, rows, col, rtd_peak(opened(rtd))


def wall(rows, col):
    w = [r[col["wall_s"]] for r in rows]
    return w[0] + sum(max(0.0, b - a) for a, b in zip(w, w[1:]))


def rtd_peak(f):
    """The centre of the RTD's fullest bin (ms), the unwetted bin left out."""
    rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    head = rows[0]
    data = [[float(x) for x in r] for r in rows[1:]]
    lo, hi, n = head.index("bin_low_s"), head.index("bin_high_s"), head.index("particles")
    best = max((r for r in data if r[lo] > 0.0), key=lambda r: r[n])
    return 500.0 * (best[lo] + best[hi])


def windows(rows, col, name, start, end, width, scale=1.0):
    """Means of `name` over the windows [start + i w, start + (i+1) w)."""
    means = []
    a = start
    while a + width <= end + 1e-9:
        v = [r[col[name]] for r in rows if a < r[col["time_s"]] <= a + width + 1e-12]
        if v:
            means.append(scale * sum(v) / len(v))
        a += width
    return means


def main():
    if len(sys.argv) < 7:
        sys.exit(
            "usage: coarse_error.py FULL_SUMMARY FULL_RTD FULL_SERIES K_SUMMARY K_RTD K_SERIES [WINDOW_S]"
        )
    width = float(sys.argv[7]) if len(sys.argv) > 7 else 0.5
    full, fr, fc, fpeak = load(*sys.argv[1:4])
    cg, cr, cc, cpeak = load(*sys.argv[4:7])
    k = cg.get("coarse_grain", 1.0)
    start = full["coupled_time_s"] - full["statistics_time_s"]
    end = full["coupled_time_s"]
    cstart = cg["coupled_time_s"] - cg["statistics_time_s"]
    cend = cg["coupled_time_s"]
    print(f"| quantity | full run (k = 1) | k = {k:g} | difference | full run's window scatter (sd of {width:g} s window means) | difference / scatter |")
    print("|---|---:|---:|---:|---:|---:|")
    series = [
        ("tube solids flux (kg/s)", "tube_flux_kg_s", 1.0, 1.0, "{:.4f}"),
        ("bed height, 95th percentile (m)", "bed_height_m", 1.0, 1.0, "{:.4f}"),
        ("pressure drop / weight", "dp_over_weight", 1.0, 1.0, "{:.4f}"),
        ("real particles in the spray zone", "in_spray_zone", 1.0, k**3, "{:.1f}"),
    ]
    for label, name, s_full, s_cg, fmt in series:
        if name not in fc or name not in cc:
            continue
        fw = windows(fr, fc, name, start, end, width, s_full)
        cw = windows(cr, cc, name, cstart, cend, width, s_cg)
        fm, cm = statistics.mean(fw), statistics.mean(cw)
        if fm == 0.0 and cm == 0.0:
            continue  # not in this apparatus (a tube's flux without a tube)
        sd = statistics.stdev(fw) if len(fw) > 1 else math.nan
        ratio = f"{(cm - fm) / sd:+.2f}" if sd > 0.0 else "-"
        print(
            f"| {label} | {fmt.format(fm)} | {fmt.format(cm)} | {fmt.format(cm - fm)} | "
            f"{fmt.format(sd)} | {ratio} |"
        )

    def q(s, key, i):
        v = s.get(key)
        return v[i] if isinstance(v, list) and v[i] is not None else math.nan

    plain = [
        ("pass time p10 (ms)", 1e3 * q(full, "pass_duration_p10_p50_p90_s", 0), 1e3 * q(cg, "pass_duration_p10_p50_p90_s", 0), "{:.2f}"),
        ("pass time p50 (ms)", 1e3 * q(full, "pass_duration_p10_p50_p90_s", 1), 1e3 * q(cg, "pass_duration_p10_p50_p90_s", 1), "{:.2f}"),
        ("pass time p90 (ms)", 1e3 * q(full, "pass_duration_p10_p50_p90_s", 2), 1e3 * q(cg, "pass_duration_p10_p50_p90_s", 2), "{:.2f}"),
        ("RTD peak (ms, its fullest bin)", fpeak, cpeak, "{:.2f}"),
        ("unwetted fraction", full["unwetted_fraction"], cg["unwetted_fraction"], "{:.4f}"),
        ("tube cycle p10 (s)", q(full, "tube_cycle_p10_p50_p90_s", 0), q(cg, "tube_cycle_p10_p50_p90_s", 0), "{:.3f}"),
        ("tube cycle p50 (s)", q(full, "tube_cycle_p10_p50_p90_s", 1), q(cg, "tube_cycle_p10_p50_p90_s", 1), "{:.3f}"),
        ("tube cycle p90 (s)", q(full, "tube_cycle_p10_p50_p90_s", 2), q(cg, "tube_cycle_p10_p50_p90_s", 2), "{:.3f}"),
        ("coating CV at the end", full["coating_cv"], cg["coating_cv"], "{:.3f}"),
        ("overspray / sprayed", full["liquid_overspray_kg"] / full["liquid_sprayed_kg"], cg["liquid_overspray_kg"] / cg["liquid_sprayed_kg"], "{:.4f}"),
        ("wall time of the coupled run (s)", wall(fr, fc), wall(cr, cc), "{:.0f}"),
    ]
    for label, a, b, fmt in plain:
        if math.isnan(a) and math.isnan(b):
            continue  # not in this apparatus (a tube's cycles without a tube)
        print(f"| {label} | {fmt.format(a)} | {fmt.format(b)} | {fmt.format(b - a)} | - | - |")


if __name__ == "__main__":
    main()
