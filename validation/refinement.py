#!/usr/bin/python3
"""Adaptive particle refinement (docs/theory.md, "Adaptive particle refinement"): each refined
run against the uniform runs at its coarse and at its fine spacing.

1. Taylor–Green vortex (Re = 100, the shipped case) at L/Δx = 25 with a band 0.3 < y < 0.7
   refined to L/Δx = 50: E/E0 against exp(−16π²νt/L²), beside the uniform runs at L/Δx = 25
   and 50.
2. Dam break (the Colagrossi–Landrini tank) at H/Δx = 20 with the far wall's corner refined to
   H/Δx = 40 (the surge's free surface crosses the level boundary): the wall pressure at P1
   and P4 averaged over t = 0.6–1.2 s, the surge's arrival at P1, beside the uniform runs, or
   when the guard stopped the refined run.
3. Unless --quick: flow past a circular cylinder at Re = 100 in a channel 36 D wide (blockage
   2.8 %), D/Δx = 6 in the far field, two nested boxes (D/Δx = 12 over the near wake, 24 around
   the cylinder and the near wake): C_D, C_L' and St from t = 70 s to 100 s (the shedding
   starts later than in the uniform runs: at t = 46 s its lift amplitude is still growing; a
   run to t = 46 s took 73 min on 2 busy cores).

Writes refinement.md."""
import os

import numpy as np

import common
import cylinder as cylinder_study  # validation/cylinder.py: the shedding statistics


def taylor_green(args, out):
    rows = []
    nu = 0.01
    runs = [("uniform L/Δx = 25", "tg_25", ["resolution.dx=0.04"]),
            ("refined band, L/Δx = 25 / 50", "tg_25_50",
             ["resolution.dx=0.04", 'refinement=[{shape="box", min=[-0.1, 0.3], max=[1.1, 0.7]}]']),
            ("uniform L/Δx = 50", "tg_50", ["resolution.dx=0.02"])]
    for label, tag, sets in runs:
        run = common.run_case(args, "taylor_green", os.path.join(out, tag),
                              sets + ["time.end=1.5", "output.vtk=false", 'output.snapshots="none"'])
        d = common.dpio.read_csv(os.path.join(run, "diagnostics.csv"))
        t, e = d["time"], d["kinetic_energy"] / d["kinetic_energy"][0]
        cells = [label]
        for tt in (0.5, 1.0, 1.5):
            i = int(np.argmin(abs(t - tt)))
            cells.append(f"{100 * (e[i] / np.exp(-16 * np.pi ** 2 * nu * t[i]) - 1):+.1f} %")
        rows.append(cells)
    return rows


def dambreak(args, out):
    rows = []
    runs = [("uniform H/Δx = 20", "db_20", ["resolution.dx=0.03"]),
            ("far wall refined, H/Δx = 20 / 40", "db_20_40",
             ["resolution.dx=0.03", 'refinement=[{shape="box", min=[2.5, -0.5], max=[3.6, 1.2]}]']),
            ("uniform H/Δx = 40", "db_40", ["resolution.dx=0.015"])]
    for label, tag, sets in runs:
        run = common.run_case(args, "dambreak", os.path.join(out, tag),
                              sets + ["time.end=1.2", "output.vtk=false", 'output.snapshots="none"'], guard_stop_ok=True)
        d = common.dpio.read_csv(os.path.join(run, "probes.csv"))
        t = d["time"]
        names = [k for k in d if k.startswith("p_")]
        p1, p4 = np.nan_to_num(d[names[0]]), np.nan_to_num(d[names[3]])
        arrival = t[np.argmax(p1 > 100.0)]
        if not common.reached_end(run, 1.2):
            rows.append([label, f"stopped by the guard at t = {t[-1]:.3f} s", "", f"{arrival:.3f}"])
            continue
        sel = (t >= 0.6) & (t <= 1.2)
        rows.append([label, f"{np.trapz(p1[sel], t[sel]) / 0.6:.0f}", f"{np.trapz(p4[sel], t[sel]) / 0.6:.0f}",
                     f"{arrival:.3f}"])
    return rows


def cylinder(args, out):
    sets = ["resolution.dx=0.16666666666666666", "domain.min=[-5.0, -18.0]", "domain.max=[12.0, 18.0]",
            "fluid.0.min=[-5.0, -18.0]", "fluid.0.max=[12.0, 18.0]", "time.end=100", "time.output_interval=2.0",
            'output.snapshots="none"',
            'refinement=[{name="wake", shape="box", min=[-2.0, -3.0], max=[9.0, 3.0]}, '
            '{name="near", level=2, shape="box", min=[-1.2, -1.5], max=[6.0, 1.5]}]']
    run = common.run_case(args, "cylinder_re100", os.path.join(out, "cylinder_6_24"), sets)
    d = common.dpio.read_csv(os.path.join(run, "bodies.csv"))
    st = cylinder_study.shedding_statistics(d["time"], d["cylinder_CD"], d["cylinder_CL"], 70.0)
    return [["D/Δx = 6 / 12 / 24, channel 36 D", f"{st['cd']:.3f}", f"{st['cl_amp']:.3f}", f"{st['st']:.4f}"]]


def main():
    args = common.arguments(__doc__).parse_args()
    out = common.results_dir(args, "refinement")
    md = os.path.join(out, "refinement.md")
    tg = taylor_green(args, out)
    db = dambreak(args, out)
    with open(md, "w") as f:
        f.write("Taylor–Green vortex, E/E0 against exp(−16π²νt/L²):\n\n")
    common.write_table(md + ".tg", ["run", "t = 0.5 s", "t = 1 s", "t = 1.5 s"], tg)
    common.write_table(md + ".db", ["run", "mean p(P1) [Pa]", "mean p(P4) [Pa]", "arrival at P1 [s]"], db)
    if not args.quick:
        common.write_table(md + ".cyl", ["run", "C_D", "C_L'", "St"], cylinder(args, out))
    with open(md, "a") as f:
        for part in (".tg", ".db", ".cyl"):
            if os.path.exists(md + part):
                with open(md + part) as p:
                    f.write(p.read() + "\n")
                os.remove(md + part)


if __name__ == "__main__":
    main()
