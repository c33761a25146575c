"""Lid-driven cavity at Re = 100 versus Ghia, Ghia & Shin (1982): centre-line velocities at two
or three resolutions. Writes cavity.png and cavity.md."""
import os

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import common


def shepard(points, values, vol, where, h):
    """SPH (Shepard) interpolation of fluid values at the points `where`, Wendland C2."""
    out = []
    for x in where:
        r = np.hypot(*(points - x).T) / h
        w = np.where(r < 2, (1 - r / 2) ** 4 * (2 * r + 1), 0.0) * vol
        out.append((w[:, None] * values).sum(0) / max(w.sum(), 1e-300))
    return np.array(out)


def main():
    parser = common.arguments(__doc__)
    parser.add_argument("--dx", type=float, nargs="+", help="the resolutions to run (default 0.04 0.02 0.01)")
    args = parser.parse_args()
    out = common.results_dir(args, "cavity")
    resolutions = args.dx or ([0.04] if args.quick else [0.04, 0.02, 0.01])
    end = 5.0 if args.quick else 20.0
    gu = np.array(common.reference("ghia1982_re100.txt", "u_vertical"))
    gv = np.array(common.reference("ghia1982_re100.txt", "v_horizontal"))
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 4.2))
    a1.plot(gu[:, 1], gu[:, 0], "ko", mfc="none", label="Ghia et al. 1982")
    a2.plot(gv[:, 0], gv[:, 1], "ko", mfc="none", label="Ghia et al. 1982")
    rows = []
    s = np.linspace(0, 1, 101)
    for dx in resolutions:
        run = common.run_case(args, "cavity", os.path.join(out, f"dx{dx:g}"),
                              [f"resolution.dx={dx}", f"time.end={end}", f"time.output_interval={end / 10}",
                               'output.snapshots="last"'])
        t, d, fluid = common.frames(run)[-1]
        pts = d["points"][fluid][:, :2]
        vel = d["arrays"]["velocity"][fluid][:, :2]
        vol = 1000.0 * dx * dx / d["arrays"]["density"][fluid]  # m/ρ (ρ0 = 1000, lattice masses)
        h = 2 * dx
        u_line = shepard(pts, vel, vol, np.c_[np.full_like(s, 0.5), s], h)[:, 0]
        v_line = shepard(pts, vel, vol, np.c_[s, np.full_like(s, 0.5)], h)[:, 1]
        a1.plot(u_line, s, "-", label=f"L/Δx = {1 / dx:g}")
        a2.plot(s, v_line, "-", label=f"L/Δx = {1 / dx:g}")
        keep_u = (gu[:, 0] > 0.02) & (gu[:, 0] < 0.98)
        keep_v = (gv[:, 0] > 0.02) & (gv[:, 0] < 0.98)
        eu = np.interp(gu[keep_u, 0], s, u_line) - gu[keep_u, 1]
        ev = np.interp(gv[keep_v, 0], s, v_line) - gv[keep_v, 1]
        rows.append([f"{1 / dx:g}", f"{t:g}", f"{np.sqrt(np.mean(eu ** 2)):.4f}", f"{np.abs(eu).max():.4f}",
                     f"{np.sqrt(np.mean(ev ** 2)):.4f}", f"{np.abs(ev).max():.4f}", f"{u_line.min():.4f}"])
    a1.set_xlabel("u / U on x = 0.5")
    a1.set_ylabel("y / L")
    a2.set_xlabel("x / L")
    a2.set_ylabel("v / U on y = 0.5")
    for a in (a1, a2):
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "cavity.png"), dpi=110)
    print("wrote", os.path.join(out, "cavity.png"))
    common.write_table(os.path.join(out, "cavity.md"),
                       ["L/Δx", "t [s]", "RMS u error", "max u error", "RMS v error", "max v error",
                        "min u (Ghia −0.2109)"], rows)


if __name__ == "__main__":
    main()
