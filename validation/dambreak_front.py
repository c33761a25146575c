"""Dam-break surge front versus Martin & Moyce (1952): the column a wide and 2a high in the
dambreak_martin_moyce case, at two or three resolutions. Writes front.png and front.md."""
import os

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import common

G = 9.81


def surge_front(points, fluid, dx):
    """The furthest fluid particle along x with at least 3 fluid particles within 2Δx
    (a lone droplet ahead of the front does not count)."""
    p = points[fluid][:, :2]
    order = np.argsort(-p[:, 0])
    for i in order[:200]:
        if np.sum(np.hypot(*(p - p[i]).T) < 2 * dx) >= 4:
            return p[i, 0]
    return p[:, 0].max()


def main():
    args = common.arguments(__doc__).parse_args()
    out = common.results_dir(args, "dambreak_front")
    a = 1.0
    resolutions = [0.05, 0.025] if args.quick else [0.05, 0.025, 0.0125]
    mm1 = np.array(common.reference("dambreak_front_martin_moyce_1952.txt", "mm_data_1"))
    mm2 = np.array(common.reference("dambreak_front_martin_moyce_1952.txt", "mm_data_2"))
    T_scale = np.sqrt(2 * G / a)
    end = 0.7 if args.quick else 0.8
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.plot(mm1[:, 0], mm1[:, 1], "ks", mfc="none", label="Martin & Moyce 1952, a = 1.125 in")
    ax.plot(mm2[:, 0], mm2[:, 1], "k^", mfc="none", label="Martin & Moyce 1952, a = 2.25 in")
    rows = []
    for dx in resolutions:
        run = common.run_case(args, "dambreak_martin_moyce", os.path.join(out, f"dx{dx:g}"),
                              [f"resolution.dx={dx}", f"time.end={end}", "time.output_interval=0.02",
                               'output.snapshots="last"'])
        T, Z = [], []
        for t, d, fluid in common.frames(run):
            T.append(t * T_scale)
            Z.append(surge_front(d["points"], fluid, dx) / a)
        T, Z = np.array(T), np.array(Z)
        ax.plot(T, Z, "-", label=f"deltaplus, a/Δx = {a / dx:g}")
        inside = (mm2[:, 0] >= T.min()) & (mm2[:, 0] <= T.max()) & (mm2[:, 1] < 3.9)
        err = np.interp(mm2[inside, 0], T, Z) / mm2[inside, 1] - 1
        rows.append([f"{a / dx:g}", f"{100 * np.mean(err):+.1f} %", f"{100 * np.max(np.abs(err)):.1f} %",
                     f"{np.interp(2.0, T, Z):.3f}", f"{np.interp(3.0, T, Z):.3f}"])
    ax.set_xlabel("T = t sqrt(2g/a)")
    ax.set_ylabel("Z = x_front / a")
    ax.set_xlim(0, 3.6)
    ax.set_ylim(1, 4.2)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "front.png"), dpi=110)
    print("wrote", os.path.join(out, "front.png"))
    common.write_table(os.path.join(out, "front.md"),
                       ["a/Δx", "mean Z error vs M&M (a = 2.25 in)", "max |error|", "Z at T = 2", "Z at T = 3"], rows)


if __name__ == "__main__":
    main()
