#!/usr/bin/env python3
"""A model of the DEM on ranks for a coater larger than one machine.

    python3 benches/cluster_model.py [RATE] [GHOST_COST] [BYTES_PER_PARTICLE]

The bed: N = 1e7 of the paper's particles (d 3 mm) at a solids fraction
of 0.55 in a cylinder as tall as it is wide (0.69 m), the dense case.
Each rank's step costs (owned + g * ghosts) / RATE of compute, RATE the
particle-steps per second of one rank on one core (the slowest of the
one-rank rounds on the 45,000 poured bed here, 3.0e6,
`benches/peers/liggghts_poured_bed.sh`, book/src/measured/
dem_ranks_poured_bed.md) and g a ghost's cost against an owned
particle's (a ghost pays its drift, its wall contacts and its pairs with
owned particles, fewer than half of its pairs, not those with other
ghosts: g = 0.5 is an assumption, not measured: the poured bed's ghosts
are 4 % of a rank's particles, too few to time apart), plus its messages: per step the ghosts' update, 96 bytes
a ghost from the rank that owns it, and one all-gather of a byte for the
list criterion (log2 P latencies); on an InfiniBand HDR cluster a
latency of 1.5 us and 20 GB/s a link (stated, not measured here).

Memory: BYTES_PER_PARTICLE held per particle, owned or ghost (1,170:
the one engine's peak resident memory on the 45,000 bed, 52.8 MB with the
program and the bed's text, /usr/bin/time -f %M).

Two decompositions: granflow-parallel's slabs along the height (each at
least the halo, 2 r + skin = 3.6 mm, thick: at most H / halo ranks), and
cubic blocks (not built: the model's case for building them), whose
ghost shell is six faces of a block. Prints one markdown table.
"""
import math
import sys

rate = float(sys.argv[1]) if len(sys.argv) > 1 else 3.0e6
g = float(sys.argv[2]) if len(sys.argv) > 2 else 0.5
per_particle = float(sys.argv[3]) if len(sys.argv) > 3 else 1170.0

N = 1e7
d = 3e-3
phi = 0.55
skin = 6e-4
halo = d + skin
vp = math.pi / 6 * d**3
volume = N * vp / phi
D = (4 * volume / math.pi) ** (1 / 3)
H = D
area = math.pi / 4 * D**2
density = phi / vp  # particles per m3
latency, bandwidth = 1.5e-6, 20e9

t1 = N / rate
print(f"The bed: {N:.0e} particles in a cylinder {D:.2f} m wide and tall; halo {halo*1e3:.1f} mm; "
      f"one rank {rate:.3g} particle-steps/s, a ghost {g} of a particle's cost, "
      f"{per_particle:.0f} bytes of memory a particle held (owned or ghost).")
print()
print("| ranks | decomposition | owned per rank | ghosts per rank | compute per step (ms) | messages per step (ms) | efficiency | memory per rank (MB) |")
print("|---:|---|---:|---:|---:|---:|---:|---:|")
for P in [64, 128, 191, 256, 512, 1024]:
    n = N / P
    rows = []
    if H / P >= halo:
        ghosts = 2 * density * area * halo
        msgs = 2
        rows.append(("slabs", ghosts, msgs))
    else:
        rows.append(("slabs", None, None))
    side = (volume / P) ** (1 / 3)
    rows.append(("blocks", 6 * side**2 * halo * density, 26))
    for name, ghosts, msgs in rows:
        if ghosts is None:
            print(f"| {P} | {name} | - | - | - | - | refused: a slab {H/P*1e3:.1f} mm < halo | - |")
            continue
        compute = (n + g * ghosts) / rate
        comm = msgs * latency + ghosts * 96 / bandwidth + math.log2(P) * latency
        eff = t1 / (P * (compute + comm))
        mem = (n + ghosts) * per_particle / 1e6
        print(f"| {P} | {name} | {n:,.0f} | {ghosts:,.0f} | {compute*1e3:.1f} | {comm*1e3:.3f} | {eff:.2f} | {mem:.0f} |")
