"""Hydrostatic tank: pressure profile after t sqrt(g/H) = 10 versus ρ0 g (H − y), at three
resolutions, 2D (and the 3D tank). Writes hydrostatic.png and hydrostatic.md."""
import os

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import common

G = 9.81


def main():
    args = common.arguments(__doc__).parse_args()
    out = common.results_dir(args, "hydrostatic")
    resolutions = [0.05] if args.quick else [0.05, 0.025, 0.0125]
    fig, ax = plt.subplots(figsize=(5, 4.5))
    rows = []
    for case, H, dxs in (("hydrostatic", 1.0, resolutions), ("hydrostatic_3d", 0.5, [0.05])):
        for dx in dxs:
            run = common.run_case(args, case, os.path.join(out, f"{case}_dx{dx:g}"),
                                  [f"resolution.dx={dx}", 'output.snapshots="none"'])
            t, d, fluid = common.frames(run)[-1]
            dim = 3 if case.endswith("3d") else 2
            y = d["points"][fluid][:, dim - 1]
            p = d["arrays"]["pressure"][fluid]
            exact = 1000.0 * G * (H - y)
            deep = y < 0.8 * H
            err = (p - exact) / (1000.0 * G * H)
            probes = common.dpio.read_csv(os.path.join(run, "probes.csv"))
            diag = common.dpio.read_csv(os.path.join(run, "diagnostics.csv"))
            rows.append([f"{dim}D", f"{H / dx:g}", f"{t * np.sqrt(G / H):.1f}",
                         f"{100 * np.mean(err[deep]):+.2f} %", f"{100 * np.abs(err[deep]).max():.2f} %",
                         f"{diag['max_speed'][-1] / np.sqrt(G * H):.2e}",
                         f"{100 * (diag['total_mass'][-1] / diag['total_mass'][0] - 1):+.1e} %"])
            if dim == 2:
                ax.plot(p / (1000 * G * H), y / H, ".", ms=2, label=f"2D, H/Δx = {H / dx:g}")
            del probes
    yy = np.linspace(0, 1, 20)
    ax.plot(1 - yy, yy, "k-", label="ρ0 g (H − y)")
    ax.set_xlabel("p / (ρ0 g H)")
    ax.set_ylabel("y / H")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "hydrostatic.png"), dpi=110)
    print("wrote", os.path.join(out, "hydrostatic.png"))
    common.write_table(os.path.join(out, "hydrostatic.md"),
                       ["dim", "H/Δx", "t sqrt(g/H)", "mean p error (y < 0.8H), of ρ0gH", "max |error|",
                        "max |u| / sqrt(gH)", "mass change"], rows)


if __name__ == "__main__":
    main()
