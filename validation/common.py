"""Shared helpers of the validation scripts: run a case with the CLI, read its output."""
import argparse
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "tools"))
import dpio  # noqa: E402  (tools/dpio.py: our VTP / PVD / CSV readers)


def arguments(description):
    """The options every validation script takes."""
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--deltaplus", default=os.path.join(ROOT, "build", "release", "deltaplus"))
    p.add_argument("--quick", action="store_true", help="a small, fast run (for checking the script)")
    p.add_argument("--out", default=None, help="results folder (default validation/results/<name>)")
    p.add_argument("--reuse", action="store_true", help="reuse existing run folders instead of running again")
    return p


def results_dir(args, name):
    d = args.out or os.path.join(HERE, "results", name)
    os.makedirs(d, exist_ok=True)
    return d


def run_case(args, case, out_dir, sets=(), guard_stop_ok=False):
    """Run `deltaplus run case --out out_dir --set ...` (skipped with --reuse if done). With
    `guard_stop_ok`, a run the guard stopped (exit status 3: unstable, the last good state
    kept) is returned for analysis like a finished one (`reached_end` tells them apart)."""
    if args.reuse and (os.path.exists(os.path.join(out_dir, "particles.pvd")) or finished(out_dir)):
        return out_dir
    cmd = [args.deltaplus, "run", case, "--out", out_dir, "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    print("  $", " ".join(cmd), flush=True)
    rc = subprocess.run(cmd).returncode
    if rc != 0 and not (guard_stop_ok and rc == 3):
        raise subprocess.CalledProcessError(rc, cmd)
    return out_dir


def finished(run_dir):
    """Whether run.log holds a run's closing summary (a run without VTK output, done)."""
    log = os.path.join(run_dir, "run.log")
    if not os.path.exists(log):
        return False
    with open(log) as f:
        return " s wall clock (" in f.read()


def reached_end(run_dir, end):
    """Whether the run in run_dir got to t = end (not stopped by the guard before it)."""
    return dpio.read_csv(os.path.join(run_dir, "diagnostics.csv"))["time"][-1] >= end - 1e-9


def frames(run_dir):
    """(time, data) for every VTK frame of a run, fluid only."""
    out = []
    for t, f in dpio.read_pvd(os.path.join(run_dir, "particles.pvd")):
        d = dpio.read_vtp(f)
        fluid = d["arrays"]["kind"] == 0
        out.append((t, d, fluid))
    return out


def write_table(path, header, rows):
    """A markdown table."""
    with open(path, "w") as f:
        f.write("| " + " | ".join(header) + " |\n")
        f.write("|" + "---|" * len(header) + "\n")
        for r in rows:
            f.write("| " + " | ".join(str(x) for x in r) + " |\n")
    with open(path) as f:
        print(f.read())


def reference(name, section=None):
    """Two-column blocks of validation/data/<name>; `section` selects the block after a
    comment line containing it."""
    rows, active = [], section is None
    with open(os.path.join(HERE, "data", name)) as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            if line.startswith("#"):
                if section is not None:
                    active = section in line
                continue
            if active:
                a, b = line.split()[:2]
                rows.append((float(a), float(b)))
    return rows


def fit_added_mass(run, body, axis, amp, freq, radius, t_from, rho0=1000.0):
    """A body driven q = amp sin(2π freq t) along `axis` ("x" or "y"): its force from bodies.csv
    fitted by least squares over t ≥ t_from as F = −m_a q̈ − c q̇ + F0. Returns (C_a, c, F0,
    rms residual / max |F|, pressure-part C_a, t, data), C_a = m_a / (ρ0 π radius²)."""
    d = dpio.read_csv(os.path.join(run, "bodies.csv"))
    t = np.asarray(d["time"])
    m = t >= t_from
    w = 2 * np.pi * freq
    acc, vel = -amp * w * w * np.sin(w * t[m]), amp * w * np.cos(w * t[m])
    M = np.column_stack([acc, vel, np.ones_like(acc)])
    F = np.asarray(d[f"{body}_F{axis}"])[m]
    c = np.linalg.lstsq(M, F, rcond=None)[0]
    cp = np.linalg.lstsq(M, np.asarray(d[f"{body}_Fp{axis}"])[m], rcond=None)[0]
    resid = F - M @ c
    area = np.pi * radius ** 2
    return (-c[0] / (rho0 * area), -c[1], c[2], resid.std() / np.abs(F).max(), -cp[0] / (rho0 * area), t, d)
