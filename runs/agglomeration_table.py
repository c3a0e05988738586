"""The agglomeration chapter's table: the two quick apparatus with the
binder (scenes/agglomeration/*.toml), from their summaries in
book/src/runs/agglomeration/. Prints markdown; a run not recorded is said
so.

    python3 runs/agglomeration_table.py book/src/runs/agglomeration
"""
import json
import os
import sys

RUNS = [
    ("Wurster (6,000)", "wurster_quick"),
    ("top-spray (2,000)", "top_spray_quick"),
]


def main(folder):
    rows = []
    for label, name in RUNS:
        path = os.path.join(folder, name + ".summary.json")
        if not os.path.exists(path):
            rows.append(f"| {label} | not run | | | | | | | | | |")
            continue
        s = json.load(open(path))
        a = s.get("agglomeration", {})
        e = a.get("extended", {})
        rows.append(
            "| {} | {:.2f} | {:.3f} | {:.3f} | {} | {} | {} | {} | {} | {:.2f} / {:.3f} | {:.2f} / {:.3f} |".format(
                label,
                s.get("statistics_time_s", 0.0),
                s.get("residence_cv", float("nan")),
                s.get("coating_cv", float("nan")),
                a.get("bridges", 0),
                a.get("bonds", 0),
                e.get("kernel_events", 0),
                e.get("splits_not_modelled", 0),
                e.get("agglomerates", 0),
                1e3 * e.get("mass_d50_m", 0.0),
                e.get("mass_span", 0.0),
                1e3 * a.get("mass_d50_m", 0.0),
                a.get("mass_span", 0.0),
            )
        )
    print(
        "| apparatus | statistics (s) | residence CV | coating CV | bridges at the end | bonds | stuck collisions counted | splits (not modelled) | agglomerates after the process time | d50 (mm) / span after the process time | d50 (mm) / span at the run's end |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        print(r)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "book/src/runs/agglomeration")
