"""Long-run conservation on the closed tank: the hydrostatic case with the tank closed on top,
10^4 steps of fixed Δt (time.dt_max below the CFL limit). Total mass must be exact (constant
particle masses); the drift of the total energy E = kinetic + potential, normalised by M g H,
must stay within BOUND (measured 5.6e-5 at H/Δx = 40). Writes conservation.md and conservation.png."""
import os
import struct
import subprocess
import sys

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import common

G, H = 9.81, 1.0
BOUND = 1e-4  # |E(t) − E(0)| / (M g H) over the run


def fluid_masses(checkpoint):
    """{particle id: mass} from the FLUI section of a checkpoint (io/checkpoint.hpp)."""
    with open(checkpoint, "rb") as f:
        b = f.read()
    at = 32
    while at < len(b):
        tag, length = b[at:at + 4], struct.unpack_from("<Q", b, at + 4)[0]
        at += 12
        if tag == b"FLUI":
            arrays, k = [], at + 12  # f64 spacing, u32 array count
            for _ in range(struct.unpack_from("<I", b, at + 8)[0]):
                elem, count = struct.unpack_from("<IQ", b, k)
                arrays.append(b[k + 12:k + 12 + elem * count])
                k += 12 + elem * count
            mass = np.frombuffer(arrays[4], dtype="<f8")  # pos, vel, rho, p, mass, vol, id, …
            ids = np.frombuffer(arrays[6], dtype="<i8")
            return dict(zip(ids.tolist(), mass.tolist()))
        at += length
    raise ValueError(f"{checkpoint}: no FLUI section")


def main():
    args = common.arguments(__doc__).parse_args()
    out = common.results_dir(args, "conservation")
    # dt_max sits below the acoustic limit h/c0 (1.6e-3 s at dx = 0.025, 3.2e-3 s at 0.05).
    dx, dt, steps = (0.05, 0.003, 1000) if args.quick else (0.025, 0.0015, 10000)
    end = dt * steps
    sets = [f"resolution.dx={dx}", "walls.0.top=true", f"time.dt_max={dt}", f"time.end={end:g}",
            f"time.output_interval={end / 100:g}", "output.vtk=false", 'output.snapshots="none"']
    run = common.run_case(args, "hydrostatic", os.path.join(out, f"closed_tank_dx{dx:g}"), sets)
    # The masses after one step, from the checkpoint of a run stopped there (exit code 4).
    first = os.path.join(out, f"closed_tank_dx{dx:g}_step1")
    cmd = [args.deltaplus, "run", "hydrostatic", "--out", first, "--quiet", "--stop-at-step", "1"]
    subprocess.run(cmd + [a for s_ in sets for a in ("--set", s_)], check=False, stderr=subprocess.DEVNULL)
    m0, m1 = fluid_masses(os.path.join(first, "checkpoint.bin")), fluid_masses(os.path.join(run, "checkpoint.bin"))
    masses_exact = m0 == m1  # every particle's mass, bit for bit
    total0, total1 = (sum(m[k] for k in sorted(m)) for m in (m0, m1))
    d = common.dpio.read_csv(os.path.join(run, "diagnostics.csv"))
    mass = d["total_mass"]
    energy = d["kinetic_energy"] + d["potential_energy"]
    scale = mass[0] * G * H
    drift = (energy - energy[0]) / scale
    kinetic = d["kinetic_energy"] / scale
    # Σm in the diagnostics is summed in the particles' current (re-sorted) order: it may move
    # by round-off (an ulp or so); summed in id order it is exact.
    mass_exact = masses_exact and total0 == total1 and float(np.ptp(mass) / mass[0]) < 1e-14
    worst = float(np.abs(drift).max())
    made = int(d["step"][-1])

    rows = [["steps", f"{made}"], ["Δt", f"{dt:g} s (time.dt_max; shortened only to land on output times)"], ["H/Δx", f"{H / dx:g}"],
            ["t sqrt(g/H)", f"{d['time'][-1] * np.sqrt(G / H):.1f}"],
            ["particle masses", "bit for bit the same after the run" if masses_exact else "CHANGED"],
            ["Σm in id order", "exact" if total0 == total1 else f"changed by {(total1 - total0) / total0:.2e}"],
            ["Σm in the diagnostics (current order)", f"varies by {np.ptp(mass) / mass[0]:.1e} (round-off of the order)"],
            ["max \\|E − E(0)\\| / (M g H)", f"{worst:.2e} (bound {BOUND:g})"],
            ["final (E − E(0)) / (M g H)", f"{drift[-1]:+.2e}"],
            ["max kinetic energy / (M g H)", f"{kinetic.max():.2e}"]]
    common.write_table(os.path.join(out, "conservation.md"), ["quantity", "value"], rows)

    fig, ax = plt.subplots(figsize=(5.5, 3.5))
    ax.plot(d["step"], drift, label="(E − E(0)) / (M g H)")
    ax.plot(d["step"], kinetic, label="kinetic / (M g H)")
    ax.set_xlabel("step")
    ax.legend()
    ax.set_title(f"Closed tank, H/Δx = {H / dx:g}: energy over {made} steps")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "conservation.png"), dpi=120)

    ok = mass_exact and worst <= BOUND and made >= steps
    print("conservation:", "OK" if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
