#!/usr/bin/python3
"""Elliptical drop (Monaghan 1994), with and without δ+ shifting.

A circle of radius R = 1 with u = −A0 x, v = A0 y and no gravity (cases/elliptical_drop.toml)
stretches into an ellipse with semi-axes a (x) and b (y). For incompressible inviscid flow
with a linear velocity field and p = 0 on the surface, the Euler equations reduce to
(Monaghan 1994, J. Comput. Phys. 110:399, Sec. 5.1; derived again in docs/theory.md):

    dA/dt = A² (a² − b²)/(a² + b²),   da/dt = −A a,   db/dt = A b,   a b = R²,

integrated here with RK4. The SPH semi-axes are measured two ways: from the outermost
particle (max |y| + Δx/2, the usual plot) and from the second moments of the particle cloud
(⟨x²⟩ = a²/4 for a uniform ellipse, scaled by the initial disc's own moment so that the
lattice staircase of the circle cancels). Writes validation/results/elliptical_drop/
{axes.png, surface.png, table.md}. Usage: elliptical_drop.py [--deltaplus PATH] [--quick]
"""
import argparse
import os
import subprocess
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import dpio  # noqa: E402

import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def ellipse_ode(t_end, A0=1.0, R=1.0, n=20000):
    def f(y):
        A, a, b = y
        return np.array([A * A * (a * a - b * b) / (a * a + b * b), -A * a, A * b])
    y, dt = np.array([A0, R, R]), t_end / n
    out = [(0.0, R, R)]
    for k in range(n):
        k1 = f(y); k2 = f(y + 0.5 * dt * k1); k3 = f(y + 0.5 * dt * k2); k4 = f(y + dt * k3)
        y = y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        out.append(((k + 1) * dt, y[1], y[2]))
    return np.array(out)


def axes_of(vtp, dx):
    d = dpio.read_vtp(vtp)
    fl = d["arrays"]["kind"] == 0
    x = d["points"][fl, :2]
    ext = (np.abs(x[:, 0]).max() + dx / 2, np.abs(x[:, 1]).max() + dx / 2)
    mom = (2 * np.sqrt(np.mean(x[:, 0] ** 2)), 2 * np.sqrt(np.mean(x[:, 1] ** 2)))
    return d["time"], ext, mom, x, d["arrays"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--deltaplus", default=os.path.join(ROOT, "build/release/deltaplus"))
    ap.add_argument("--quick", action="store_true", help="dx = 0.04")
    ap.add_argument("--out", default=os.path.join(ROOT, "validation/results/elliptical_drop"))
    a = ap.parse_args()
    dx = 0.04 if a.quick else 0.02
    t_end = 1.0
    os.makedirs(a.out, exist_ok=True)
    ode = ellipse_ode(t_end)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(ode[:, 0], ode[:, 2], "k-", label="ODE b(t)")
    ax.plot(ode[:, 0], ode[:, 1], "k--", label="ODE a(t)")
    rows, last = [], {}
    for mode in ("deltaplus", "none"):
        out = os.path.join(a.out, "runs", f"{mode}_dx{dx:g}")
        subprocess.run([a.deltaplus, "run", "elliptical_drop", "--out", out, "--quiet",
                        "--set", f"resolution.dx={dx}", "--set", f'shifting.mode="{mode}"',
                        "--set", 'output.snapshots="none"'], check=True)
        frames = dpio.read_run(out)
        _, ext0, mom0, _, _ = axes_of(frames[0][1], dx)
        T, B, Bm, A, Am = [], [], [], [], []
        for t, path in frames:
            _, ext, mom, x, arr = axes_of(path, dx)
            T.append(t); A.append(ext[0]); B.append(ext[1])
            Am.append(mom[0] / mom0[0]); Bm.append(mom[1] / mom0[1])
        last[mode] = (x, arr)
        label = "δ+" if mode == "deltaplus" else "no shift"
        ax.plot(T, B, "o", ms=3, label=f"b, outermost ({label})")
        ax.plot(T, Bm, "x", ms=4, label=f"b, moments ({label})")
        dg = dpio.read_csv(os.path.join(out, "diagnostics.csv"))
        ea, eb = np.interp(T[-1], ode[:, 0], ode[:, 1]), np.interp(T[-1], ode[:, 0], ode[:, 2])
        rows.append((label, T[-1], B[-1], Bm[-1], eb, A[-1], Am[-1], ea,
                     100 * (dg["fluid_volume"][-1] / dg["fluid_volume"][0] - 1), dg["max_shift"].max()))
    ax.set_xlabel("t [s]"); ax.set_ylabel("semi-axis [m]"); ax.legend(fontsize=7)
    ax.set_title(f"Elliptical drop, Δx = {dx:g}")
    fig.tight_layout(); fig.savefig(os.path.join(a.out, "axes.png"), dpi=80)

    fig, axs = plt.subplots(1, 2, figsize=(8, 6))
    for k, (mode, (x, arr)) in enumerate(last.items()):
        fl = arr["kind"] == 0
        lam = arr["lambda"][fl]
        axs[k].scatter(x[:, 0], x[:, 1], c=lam, s=3, cmap="viridis", vmin=0, vmax=1)
        s = arr["surface"][fl] == 2
        n = arr["normal"][fl][:, :2]
        axs[k].quiver(x[s, 0], x[s, 1], n[s, 0], n[s, 1], scale=25, width=0.003, color="r")
        axs[k].set_aspect("equal"); axs[k].set_title(("δ+" if mode == "deltaplus" else "no shift")
                                                     + ": λ, surface normals")
    fig.tight_layout(); fig.savefig(os.path.join(a.out, "surface.png"), dpi=70)

    lines = [f"Elliptical drop (Monaghan 1994), Δx = {dx:g}, R/Δx = {1 / dx:g}\n",
             "| run | t | b outermost | b moments | b ODE | a outermost | a moments | a ODE | volume change | max abs(δr)/Δx |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| {} | {:.2f} | {:.4f} | {:.4f} | {:.4f} | {:.4f} | {:.4f} | {:.4f} | {:+.2f} % | {:.4f} |".format(*r))
    text = "\n".join(lines) + "\n"
    open(os.path.join(a.out, "table.md"), "w").write(text)
    print(text)


if __name__ == "__main__":
    main()
