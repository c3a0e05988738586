#!/usr/bin/env python3
"""A run's time series in windows of the statistics time, as a markdown
table: the bed's height (95th percentile of the centres), the particles in
the spray zone, the pressure drop over the bed's weight, what became of the
window's suspension (deposited or overspray), the coating CV at the
window's end, the mean speed in the zone and the wall time spent.

    python3 runs/series_windows.py RUN_DIR [WINDOW_S]

RUN_DIR holds `timeseries.csv` and `scene.resolved.toml` (for the
start-up); WINDOW_S defaults to 0.5. The wall time is summed over the rows'
increments of `wall_s`, which starts again from 0 at each restart of a run
continued from checkpoints (a negative increment is a restart and counts 0).
"""

import csv
import sys
import tomllib


def main():
    if len(sys.argv) < 2:
        sys.exit("usage: series_windows.py RUN_DIR [WINDOW_S]")
    run = sys.argv[1]
    window = float(sys.argv[2]) if len(sys.argv) > 2 else 0.5
    if not window > 0.0:
        sys.exit(f"WINDOW_S must be positive, got {window}")
    startup = tomllib.load(open(f"{run}/scene.resolved.toml", "rb"))["scene"]["startup"]
    table = list(csv.reader(open(f"{run}/timeseries.csv")))
    head = table[0]
    rows = [[float(x) for x in r] for r in table[1:]]
    c = {name: head.index(name) for name in head}
    print(
        "| window (s of statistics) | bed height, 95th percentile (m) | in the spray zone | "
        "pressure drop / weight | deposited | overspray | coating CV at its end | "
        "speed in the zone (m/s) | wall (s) |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    a = startup
    while a < rows[-1][0] - 1e-9:
        b = a + window
        sel = [r for r in rows if a + 1e-9 < r[0] <= b + 1e-9]
        if not sel:
            break
        before = [r for r in rows if r[0] <= a + 1e-9]
        r0 = before[-1] if before else sel[0]
        r1 = sel[-1]
        sprayed = r1[c["sprayed_kg"]] - r0[c["sprayed_kg"]]
        dep = r1[c["deposited_kg"]] - r0[c["deposited_kg"]]
        over = r1[c["overspray_kg"]] - r0[c["overspray_kg"]]
        mean = lambda k: sum(r[c[k]] for r in sel) / len(sel)
        speeds = [r[c["spray_zone_speed_m_s"]] for r in sel if r[c["in_spray_zone"]] > 0]
        wall = sum(
            max(0.0, y[c["wall_s"]] - x[c["wall_s"]]) for x, y in zip([r0] + sel[:-1], sel)
        )
        share = lambda m: f"{100 * m / sprayed:.1f} %" if sprayed > 0 else "-"
        speed = f"{sum(speeds) / len(speeds):.2f}" if speeds else "-"
        print(
            f"| {a - startup:.1f}-{r1[0] - startup:.2f} | {mean('bed_height_m'):.3f} | "
            f"{mean('in_spray_zone'):.0f} | {mean('dp_over_weight'):.2f} | {share(dep)} | "
            f"{share(over)} | {r1[c['coating_cv']]:.2f} | {speed} | {wall:.0f} |"
        )
        a = b


if __name__ == "__main__":
    main()
