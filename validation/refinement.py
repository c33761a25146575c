#!/usr/bin/python3
"""Adaptive particle refinement (docs/theory.md, "Adaptive particle refinement"): each refined
run against the uniform runs at its coarse and at its fine spacing.

1. Taylor–Green vortex (Re = 100, the shipped case) at L/Δx = 25 with a band 0.3 < y < 0.7
   refined to L/Δx = 50, with one global Δt and with per-level Δt: E/E0 and the energy per
   unit active mass against exp(−16π²νt/L²), beside the uniform runs at L/Δx = 25 and 50.
2. Dam break (the Colagrossi–Landrini tank) at H/Δx = 20 with the far wall's corner refined to
   H/Δx = 40 (the surge's free surface crosses the level boundary), both ways of stepping: the
   wall pressure at y = 0.01 H and 0.267 H averaged over t = 0.6–1.2 s, the surge's arrival at
   the lowest probe, beside the
   uniform runs, or when the guard stopped the refined run.
3. Unless --quick: the cylinder below to t = 10 s with one global Δt and with per-level Δt: the
   wall-clock time of each (run one after the other, the same threads) and how far apart their
   drag and lift histories are.
4. Unless --quick: flow past a circular cylinder at Re = 100 in a channel 36 D wide (blockage
   2.8 %), D/Δx = 6 in the far field and a box at D/Δx = 12 over the near wake, the velocity
   inlet 5 D and 15 D upstream, from rest to t = 60 s: C_D, C_L' and St over the whole lift
   cycles of t ≥ 25 s. Then, the inlet 15 D upstream, a run to t = 50 s continued from its
   checkpoint with the zones changed on resume (docs/theory.md): a box at D/Δx = 24 about the
   cylinder and the near wake to t = 75 s (statistics from t = 56 s), then a fourth level,
   D/Δx = 48, to t = 97 s (statistics from t = 78 s), and from there a fifth, D/Δx = 96, to
   t = 115 s (statistics from t = 98.5 s); from t = 97 s at D/Δx = 48 at Re = 200 (ν halved on
   resume) to t = 111 s and on to 135 s (statistics from t = 115 s). Each with the cost against a uniform run at its
   finest spacing (run.log) and its wall clock per simulated second. Hours on 2 cores.

Writes refinement.md."""
import os
import re

import numpy as np

import common
import cylinder as cylinder_study  # validation/cylinder.py: the shedding statistics

GLOBAL, PER_LEVEL = 'time.refinement="global"', 'time.refinement="per_level"'


def velocity_error(d, fluid, t, nu):
    """rms |u − u_exact| / U(t) over the active particles of a Taylor–Green frame."""
    x, y = d["points"][:, 0], d["points"][:, 1]
    u = d["arrays"]["velocity"]
    active = fluid & (d["arrays"]["passive"] == 0) if "passive" in d["arrays"] else fluid
    k, decay = 2 * np.pi, np.exp(-8 * np.pi ** 2 * nu * t)
    ue, ve = np.sin(k * x) * np.cos(k * y) * decay, -np.cos(k * x) * np.sin(k * y) * decay
    sign = np.sign(np.sum(u[active, 0] * ue[active]))  # the case's orientation of the vortices
    err = np.hypot(u[active, 0] - sign * ue[active], u[active, 1] - sign * ve[active])
    return np.sqrt(np.mean(err ** 2)) / decay


def taylor_green(args, out):
    """E/E0 against exp(−16π²νt/L²) and the rms velocity error of the active particles."""
    rows = []
    nu = 0.01
    band = 'refinement=[{shape="box", min=[-0.1, 0.3], max=[1.1, 0.7]}]'
    runs = [("uniform L/Δx = 25", "tg_25", ["resolution.dx=0.04"]),
            ("refined band, L/Δx = 25 / 50, global Δt", "tg_25_50", ["resolution.dx=0.04", band, GLOBAL]),
            ("refined band, L/Δx = 25 / 50, per-level Δt", "tg_25_50_pl", ["resolution.dx=0.04", band, PER_LEVEL]),
            ("uniform L/Δx = 50", "tg_50", ["resolution.dx=0.02"])]
    for label, tag, sets in runs:
        run = common.run_case(args, "taylor_green", os.path.join(out, tag),
                              sets + ["time.end=1.5", "time.output_interval=0.5", 'output.snapshots="none"'])
        d = common.dpio.read_csv(os.path.join(run, "diagnostics.csv"))
        t, e = d["time"], d["kinetic_energy"] / d["kinetic_energy"][0]
        # Per unit active mass: the active particles' mass is not conserved where the
        # interface cuts coarse cells (docs/theory.md), and E over them follows it.
        m = d["total_mass"] / d["total_mass"][0]
        cells = [label]
        for per_mass in (False, True):
            for tt in (0.5, 1.0, 1.5):
                i = int(np.argmin(abs(t - tt)))
                ei = e[i] / m[i] if per_mass else e[i]
                cells.append(f"{100 * (ei / np.exp(-16 * np.pi ** 2 * nu * t[i]) - 1):+.1f} %")
        errors = {round(ft, 6): velocity_error(fd, fluid, ft, nu) for ft, fd, fluid in common.frames(run)}
        cells += [f"{100 * errors[round(tt, 6)]:.1f} %" for tt in (0.5, 1.0, 1.5)]
        cells.append(f"{d['momentum_y'].max() / d['total_mass'][0]:.2g}")
        rows.append(cells)
    return rows


def dambreak(args, out):
    rows = []
    runs = [("uniform H/Δx = 20", "db_20", ["resolution.dx=0.03"]),
            ("far wall refined, H/Δx = 20 / 40, global Δt", "db_20_40",
             ["resolution.dx=0.03", 'refinement=[{shape="box", min=[2.5, -0.5], max=[3.6, 1.2]}]', GLOBAL]),
            ("far wall refined, H/Δx = 20 / 40, per-level Δt", "db_20_40_pl",
             ["resolution.dx=0.03", 'refinement=[{shape="box", min=[2.5, -0.5], max=[3.6, 1.2]}]', PER_LEVEL]),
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


ZONES_12 = 'refinement=[{name="wake", shape="box", min=[-2.0, -3.0], max=[9.0, 3.0]}]'
ZONES_24 = ('refinement=[{name="wake", shape="box", min=[-2.0, -3.0], max=[9.0, 3.0]}, '
            '{name="near", level=2, shape="box", min=[-0.9, -1.5], max=[6.0, 1.5]}]')
# D/Δx = 48 about the cylinder: the near box reaches further upstream (a level-3 zone must lie
# inside it by its split band and a level-2 support, and hold the cylinder by a level-2
# support), and the wake box with it.
ZONES_48 = ('refinement=[{name="wake", shape="box", min=[-2.7, -3.0], max=[9.0, 3.0]}, '
            '{name="near", level=2, shape="box", min=[-1.5, -1.5], max=[6.0, 1.5]}, '
            '{name="body", level=3, shape="box", min=[-0.8, -0.8], max=[2.0, 0.8]}]')

# D/Δx = 96 at the body: a fifth level about the cylinder and the start of its shear layers,
# the level-3 box grown to hold it by its split band and a level-3 support.
ZONES_96 = ('refinement=[{name="wake", shape="box", min=[-2.7, -3.0], max=[9.0, 3.0]}, '
            '{name="near", level=2, shape="box", min=[-1.5, -1.5], max=[6.0, 1.5]}, '
            '{name="body", level=3, shape="box", min=[-0.95, -0.95], max=[2.2, 0.95]}, '
            '{name="skin", level=4, shape="box", min=[-0.65, -0.65], max=[1.2, 0.65]}]')


def cylinder_sets(end, zones=ZONES_24, inlet=15.0):
    """cylinder_re100 in the 36 D channel with its inlet `inlet` D upstream, D/Δx = 6 / 12 / 24
    (or `zones`)."""
    lo = f"[{-inlet}, -18.0]"
    return ["resolution.dx=0.16666666666666666", f"domain.min={lo}", "domain.max=[12.0, 18.0]",
            f"fluid.0.min={lo}", "fluid.0.max=[12.0, 18.0]", f"time.end={end}", "time.output_interval=2.0",
            'output.snapshots="none"', "output.vtk=false", zones]


def continue_case(args, case, src, out_dir, sets):
    """The run in `src` continued in `out_dir` (a copy) with `sets` accepted by --force:
    refinement zones changed on resume (docs/theory.md), another viscosity, a later end."""
    import shutil
    import subprocess
    if not (args.reuse and common.finished(out_dir) and common.reached_end(out_dir, float(
            next(x for x in sets if x.startswith("time.end=")).split("=")[1]))):
        shutil.rmtree(out_dir, ignore_errors=True)
        shutil.copytree(src, out_dir)
        cmd = [args.deltaplus, "run", case, "--out", out_dir, "--resume", out_dir, "--force", "--quiet"]
        for x in sets:
            cmd += ["--set", x]
        print("  $", " ".join(cmd), flush=True)
        subprocess.run(cmd, check=True)
    return out_dir


def wall_clock(run):
    """(steps, seconds, simulated seconds) of the run's last part, from its run.log."""
    with open(os.path.join(run, "run.log")) as f:
        log = f.read()
    steps, wall = re.findall(r"(\d+) steps(?: \(to step \d+\))? in ([0-9.]+) s wall clock", log)[-1]
    start = re.findall(r"resumed from .* at t = ([0-9.e+-]+) s", log)
    end = common.dpio.read_csv(os.path.join(run, "diagnostics.csv"))["time"][-1]
    return int(steps), float(wall), end - (float(start[-1]) if start else 0.0)


def time_steps(args, out):
    """The cylinder to t = 10 s both ways: cost and the difference of the force histories."""
    runs = {}
    for mode, tag in ((GLOBAL, "cylinder_t10_global"), (PER_LEVEL, "cylinder_t10_per_level")):
        run = common.run_case(args, "cylinder_re100", os.path.join(out, tag), cylinder_sets(10, inlet=5.0) + [mode])
        runs[mode] = (run, common.dpio.read_csv(os.path.join(run, "bodies.csv")))
    g, p = runs[GLOBAL][1], runs[PER_LEVEL][1]
    t = np.linspace(1.0, 10.0, 901)
    cd_g, cd_p = np.interp(t, g["time"], g["cylinder_CD"]), np.interp(t, p["time"], p["cylinder_CD"])
    cl_g, cl_p = np.interp(t, g["time"], g["cylinder_CL"]), np.interp(t, p["time"], p["cylinder_CL"])
    rows = []
    for mode, label in ((GLOBAL, "one global Δt"), (PER_LEVEL, "per-level Δt")):
        steps, wall, _ = wall_clock(runs[mode][0])
        d = runs[mode][1]
        rows.append([label, f"{steps}", f"{wall:.0f}", f"{np.interp(10.0, d['time'], d['cylinder_CD']):.3f}"])
    rows.append(["largest difference, t = 1–10 s", "", f"{wall_clock(runs[GLOBAL][0])[1] / wall_clock(runs[PER_LEVEL][0])[1]:.2f}× faster",
                 f"ΔC_D {np.max(abs(cd_g - cd_p)):.3f}, ΔC_L {np.max(abs(cl_g - cl_p)):.3f}"])
    return rows


def uniform_factor(run, last=True):
    """How many times as many particle-steps a uniform run at the finest spacing would take,
    from run.log (its last part's refinement summary)."""
    with open(os.path.join(run, "run.log")) as f:
        found = re.findall(r"would take about ([0-9.e+]+) \(([0-9.]+) times as many\)", f.read())
    return float(found[-1 if last else 0][1])


def cylinder(args, out):
    """Re = 100: the inlet 5 D and 15 D upstream at D/Δx = 6 / 12 from rest to t = 60 s; with the
    inlet 15 D upstream, D/Δx = 6 / 12 to t = 50 s, continued at D/Δx = 24 (a level added on
    resume) to t = 75 s, then at D/Δx = 48 to t = 97 s; from there at D/Δx = 96 to t = 115 s, and
    at Re = 200 to t = 111 s and on to t = 135 s."""
    inlet5 = common.run_case(args, "cylinder_re100", os.path.join(out, "cylinder_6_12_inlet5"),
                             cylinder_sets(60, ZONES_12, inlet=5.0))
    # The inlet-15 D run to t = 50 s is the refined chain's start; a copy of it goes on to 60 s.
    base = common.run_case(args, "cylinder_re100", os.path.join(out, "cylinder_6_12"), cylinder_sets(50, ZONES_12))
    inlet15 = continue_case(args, "cylinder_re100", base, os.path.join(out, "cylinder_6_12_inlet15"),
                            cylinder_sets(60, ZONES_12))
    mid = continue_case(args, "cylinder_re100", base, os.path.join(out, "cylinder_6_24"), cylinder_sets(75))
    fine = continue_case(args, "cylinder_re100", mid, os.path.join(out, "cylinder_6_48"), cylinder_sets(97, ZONES_48))
    finest = continue_case(args, "cylinder_re100", fine, os.path.join(out, "cylinder_6_96"),
                           cylinder_sets(115, ZONES_96))
    re200 = continue_case(args, "cylinder_re100", fine, os.path.join(out, "cylinder_6_48_re200"),
                          cylinder_sets(111, ZONES_48) + ["physics.nu=0.005"])
    re200 = continue_case(args, "cylinder_re100", re200, os.path.join(out, "cylinder_6_48_re200_135"),
                          cylinder_sets(135, ZONES_48) + ["physics.nu=0.005"])
    rows = []
    for label, run, t_from, t_to in (("D/Δx = 6 / 12, inlet 5 D upstream, t ≥ 25 s", inlet5, 25.0, 60.0),
                                     ("D/Δx = 6 / 12, inlet 15 D upstream, t ≥ 25 s", inlet15, 25.0, 60.0),
                                     ("D/Δx = 6 / 12 / 24, t ≥ 56 s", mid, 56.0, 75.0),
                                     ("D/Δx = 6 / 12 / 24 / 48, t ≥ 78 s", fine, 78.0, 97.0),
                                     ("D/Δx = 6 / 12 / 24 / 48 / 96, t ≥ 98.5 s", finest, 98.5, 115.0),
                                     ("Re = 200, D/Δx = 6 / 12 / 24 / 48, t ≥ 115 s", re200, 115.0, 135.0)):
        d = common.dpio.read_csv(os.path.join(run, "bodies.csv"))
        keep = d["time"] <= t_to + 1e-9
        st = cylinder_study.shedding_statistics(d["time"][keep], d["cylinder_CD"][keep], d["cylinder_CL"][keep], t_from)
        _, wall, simulated = wall_clock(run)
        rows.append([label, f"{st['cd']:.3f}", f"{st['cl_amp']:.3f}", f"{st['st']:.4f}", f"{st['cycles']}",
                     f"{uniform_factor(run):.1f}", f"{wall / simulated:.0f}"])
    return rows


def main():
    args = common.arguments(__doc__).parse_args()
    out = common.results_dir(args, "refinement")
    md = os.path.join(out, "refinement.md")
    tg = taylor_green(args, out)
    db = dambreak(args, out)
    with open(md, "w") as f:
        f.write("Taylor–Green vortex: E/E0 and the energy per unit active mass (E/M)/(E0/M0) against "
                "exp(−16π²νt/L²); the rms velocity error of the active particles over U(t); the largest mean "
                "vertical velocity Σ m v / Σ m (the exact flow has none):\n\n")
    common.write_table(md + ".tg", ["run", "E, t = 0.5 s", "E, t = 1 s", "E, t = 1.5 s", "E/M, t = 0.5 s", "t = 1 s",
                                    "t = 1.5 s", "|u − u_e|, t = 0.5 s",
                                    "t = 1 s", "t = 1.5 s", "max mean v [m/s]"], tg)
    common.write_table(md + ".db", ["run", "mean p(0.01 H) [Pa]", "mean p(0.267 H) [Pa]", "arrival at 0.01 H [s]"], db)
    if not args.quick:
        common.write_table(md + ".dt", ["cylinder to t = 10 s", "steps of level 0", "wall clock [s]", "C_D at t = 10 s"],
                           time_steps(args, out))
        common.write_table(md + ".cyl", ["run", "C_D", "C_L'", "St", "lift cycles", "uniform run's particle-steps ×",
                                         "wall clock per simulated s [s]"], cylinder(args, out))
    with open(md, "a") as f:
        for part in (".tg", ".db", ".dt", ".cyl"):
            if os.path.exists(md + part):
                with open(md + part) as p:
                    f.write(p.read() + "\n")
                os.remove(md + part)


if __name__ == "__main__":
    main()
