#!/usr/bin/python3
# tier: verification
"""Refinement zones changed on resume (`deltaplus run --resume DIR --force` with other or more
[[refinement]] zones; docs/theory.md, "Adaptive particle refinement", "Changing the zones of a
resumed run").

    test_regrid_on_resume.py --deltaplus PATH --source-dir DIR

1. Taylor–Green vortex (Re = 100, L/Δx = 25) run uniform to t = 0.25 s, resumed with the band
   0.3 < y < 0.7 refined to L/Δx = 50, to t = 0.5 s, beside the run refined from the start:
   the new level's daughters carry a quarter of a level-0 particle's mass each, exactly; the
   level-0 mass is the checkpoint's to the last bit; the velocity error (rms |u − u_exact|
   over U(t), active particles) at t = 0.5 s is within 1.25 times that of the run refined from
   the start (the daughters' fields are fits exact for quadratic fields; left at the quarters
   of the flow-displaced mothers, unrelaxed, they read 8.6 % against 1.9 %), and the energy
   within 1 % of its.
2. The cylinder in a stream (D/Δx = 5, a refined circle of radius 2.5 D at D/Δx = 10) resumed
   at t = 0.5 s with a second level, a circle of radius 1.1 D at D/Δx = 20: the body moves to
   the new finest level (as many ghosts as the run refined from the start builds there),
   bodies.csv goes on without a gap, no active fluid particle lies half a fine spacing inside
   the cylinder, and once the sharper boundary layer of the new level has formed (a transient of
   about its viscous time Δx_2²/ν = 0.25 s) the mean drag over t = 1–2 s is nearer that of
   the run with both levels from the start than half the distance of the run continued
   without the new level (the level's effect on the drag is carried, not the coarse run's).
3. A level taken away on resume is refused, naming the key and why.
Prints "N passed, M failed"; exit code 1 on any failure.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

RESULTS = {"passed": 0, "failed": 0}


def check(ok, what):
    RESULTS["passed" if ok else "failed"] += 1
    if not ok:
        print(f"FAIL: {what}", flush=True)
    return ok


def run(dp, case, out, sets, resume=False, force=False):
    cmd = [dp, "run", case, "--out", out, "--quiet", "--threads", "1"]
    if resume:
        cmd += ["--resume", out]
    if force:
        cmd.append("--force")
    for s in sets:
        cmd += ["--set", s]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    return p.returncode, p.stderr


def last_frame(dpio, d):
    t, f = dpio.read_pvd(os.path.join(d, "particles.pvd"))[-1]
    return t, dpio.read_vtp(f)


def tg_velocity_error(data, t, nu=0.01):
    """rms |u − u_exact| / U(t) over the active fluid particles."""
    a = data["arrays"]
    active = (a["kind"] == 0) & (a["passive"] == 0)
    x, y = data["points"][active, 0], data["points"][active, 1]
    u = a["velocity"][active]
    k, decay = 2 * np.pi, np.exp(-8 * np.pi ** 2 * nu * t)
    ue, ve = np.sin(k * x) * np.cos(k * y) * decay, -np.cos(k * x) * np.sin(k * y) * decay
    sign = np.sign(np.sum(u[:, 0] * ue))
    return np.sqrt(np.mean((u[:, 0] - sign * ue) ** 2 + (u[:, 1] - sign * ve) ** 2)) / decay


def taylor_green(dp, dpio, tmp):
    base = ["resolution.dx=0.04", "time.output_interval=0.25", 'output.snapshots="none"', "checkpoint.every_minutes=0"]
    band = 'refinement=[{shape="box", min=[-0.1, 0.3], max=[1.1, 0.7]}]'
    a, b = os.path.join(tmp, "tg_regrid"), os.path.join(tmp, "tg_refined")
    code, err = run(dp, "taylor_green", a, base + ["time.end=0.25"])
    check(code == 0, f"uniform Taylor–Green to 0.25 s: exit {code}\n{err}")
    _, before = last_frame(dpio, a)
    code, err = run(dp, "taylor_green", a, base + ["time.end=0.5", band], resume=True)
    check(code == 2 and "refinement[0]" in err and "--force accepts" in err,
          f"a zone added without --force: exit {code}, expected 2 naming refinement[0]\n{err}")
    code, err = run(dp, "taylor_green", a, base + ["time.end=0.5", band], resume=True, force=True)
    check(code == 0, f"resumed with a refined band: exit {code}\n{err}")
    with open(os.path.join(a, "run.log")) as f:
        log = f.read()
    check("refinement zones changed on resume" in log, "run.log does not say the zones changed on resume")
    code, err = run(dp, "taylor_green", b, base + ["time.end=0.5", band])
    check(code == 0, f"Taylor–Green refined from the start: exit {code}\n{err}")

    # Mass: each daughter a quarter of a mother, the level-0 particles untouched.
    frames = dpio.read_pvd(os.path.join(a, "particles.pvd"))
    first = dpio.read_vtp([f for t, f in frames if t > 0.25][0])
    fa = first["arrays"]
    lev0, lev1 = (fa["kind"] == 0) & (fa["level"] == 0), (fa["kind"] == 0) & (fa["level"] == 1)
    mothers = set(fa["mass"][lev0].tolist())
    check(lev1.sum() > 0 and all(4.0 * m in mothers for m in fa["mass"][lev1]),
          "a daughter's mass is not a quarter of a level-0 particle's")
    m0 = dpio.read_csv(os.path.join(a, "diagnostics.csv"))["total_mass"][0]
    check(lev0.sum() == np.sum(before["arrays"]["kind"] == 0) and abs(np.sum(fa["mass"][lev0]) / m0 - 1) < 1e-13,
          f"level 0: {lev0.sum()} particles of mass {np.sum(fa['mass'][lev0])!r} after the regrid, {m0!r} before")

    ta, da = last_frame(dpio, a)
    tb, db = last_frame(dpio, b)
    ea, eb = tg_velocity_error(da, ta), tg_velocity_error(db, tb)
    print(f"Taylor–Green at t = {ta:g} s: velocity error {100 * ea:.2f} % (refined on resume) against "
          f"{100 * eb:.2f} % (refined from the start)")
    check(abs(ta - 0.5) < 1e-9 and abs(tb - 0.5) < 1e-9, f"the runs end at {ta}, {tb}")
    check(ea <= 1.25 * eb, f"velocity error {100 * ea:.2f} % refined on resume, {100 * eb:.2f} % from the start")
    ka = dpio.read_csv(os.path.join(a, "diagnostics.csv"))["kinetic_energy"][-1]
    kb = dpio.read_csv(os.path.join(b, "diagnostics.csv"))["kinetic_energy"][-1]
    print(f"  kinetic energy at 0.5 s: {ka:.6g} against {kb:.6g} ({100 * (ka / kb - 1):+.2f} %)")
    check(abs(ka / kb - 1) < 0.01, f"kinetic energy {ka} on resume, {kb} from the start")


def cylinder(dp, dpio, tmp):
    base = ["resolution.dx=0.2", "time.output_interval=0.25", "open_boundary.ramp_time=0", "fluid.0.velocity=[1.0, 0.0]",
            'output.snapshots="none"', "checkpoint.every_minutes=0"]
    one = 'refinement=[{shape="circle", center=[0.0, 0.0], radius=2.5}]'
    two = ('refinement=[{shape="circle", center=[0.0, 0.0], radius=2.5}, '
           '{shape="circle", level=2, center=[0.0, 0.0], radius=1.1}]')
    a, b, c = (os.path.join(tmp, n) for n in ("cyl_regrid", "cyl_two", "cyl_one"))
    code, err = run(dp, "cylinder_re100", a, base + ["time.end=0.5", one])
    check(code == 0, f"cylinder with one level to 0.5 s: exit {code}\n{err}")
    stopped = os.path.join(tmp, "cyl_stopped")
    shutil.copytree(a, stopped)
    shutil.copytree(a, c)
    code, err = run(dp, "cylinder_re100", a, base + ["time.end=2.0", two], resume=True, force=True)
    check(code == 0, f"resumed with a second level: exit {code}\n{err}")
    code, err = run(dp, "cylinder_re100", c, base + ["time.end=2.0", one], resume=True, force=True)
    check(code == 0, f"resumed as it was: exit {code}\n{err}")
    code, err = run(dp, "cylinder_re100", b, base + ["time.end=2.0", two])
    check(code == 0, f"cylinder with both levels from the start: exit {code}\n{err}")

    ra = dpio.read_csv(os.path.join(a, "bodies.csv"))
    dt = np.diff(ra["time"])
    check(np.all(dt > 0) and dt.max() < 0.06, f"bodies.csv: times not increasing or a gap of {dt.max():.3g} s")
    t = np.linspace(1.0, 2.0, 401)
    mean_cd = [np.mean(np.interp(t, r["time"], r["cylinder_CD"]))
               for r in (ra, dpio.read_csv(os.path.join(b, "bodies.csv")), dpio.read_csv(os.path.join(c, "bodies.csv")))]
    regrid, start, coarse = mean_cd
    print(f"cylinder: mean C_D over t = 1–2 s {regrid:.4f} with the level added at 0.5 s, {start:.4f} with it from "
          f"the start, {coarse:.4f} without it")
    check(abs(regrid - start) < 0.5 * abs(coarse - start),
          "the level added on resume does not take the drag halfway to the run refined from the start")

    (_, d), (_, e) = last_frame(dpio, a), last_frame(dpio, b)
    ghosts = [int(np.sum(x["arrays"]["kind"] != 0)) for x in (d, e)]
    check(ghosts[0] == ghosts[1], f"{ghosts[0]} body ghosts after the regrid, {ghosts[1]} built on the finest level")
    arr = d["arrays"]
    active = (arr["kind"] == 0) & (arr["passive"] == 0)
    r = np.hypot(d["points"][active, 0], d["points"][active, 1])
    # Ghost walls hold the fluid about a spacing off; half a fine spacing is deep inside.
    check(r.min() > 0.5 - 0.5 * 0.05, f"an active fluid particle {r.min():.4f} from the cylinder's centre (radius 0.5)")

    # A level taken away: refused, naming the key.
    code, err = run(dp, "cylinder_re100", stopped, base + ["time.end=1.0", "refinement=[]"], resume=True, force=True)
    check(code == 2 and "refinement[0]" in err and "cannot remove" in err,
          f"a level taken away on resume: exit {code}, expected 2 naming refinement[0]\n{err}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--deltaplus", required=True)
    ap.add_argument("--source-dir", required=True)
    a = ap.parse_args()
    dp = os.path.abspath(a.deltaplus)
    sys.path.insert(0, os.path.join(os.path.abspath(a.source_dir), "tools"))
    import dpio  # noqa: E402

    with tempfile.TemporaryDirectory(prefix="dp_regrid_") as tmp:
        taylor_green(dp, dpio, tmp)
        cylinder(dp, dpio, tmp)
    print(f"{RESULTS['passed']} passed, {RESULTS['failed']} failed")
    return 1 if RESULTS["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
