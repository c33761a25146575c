#!/usr/bin/python3
"""Plot the CSV series of a deltaplus run against time.

    plot.py DIR

writes DIR/diagnostics.png from diagnostics.csv, and DIR/probes.png, DIR/bodies.png from
probes.csv, bodies.csv where present; prints the files written. Columns sharing a last
name part (p1_pressure, p2_pressure; kinetic_energy, total_energy) share a panel.
"""
import argparse
import math
import os
import re
import sys
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dpio  # noqa: E402


def panels(names):
    """{panel title: [columns]}: grouped by the part after the last '_', '.' or ':' when
    several columns share it, else one panel per column."""
    suffix = {n: re.split(r"[_.:]", n)[-1] for n in names}
    shared = {s for s in suffix.values() if list(suffix.values()).count(s) > 1}
    groups = OrderedDict()
    for n in names:
        groups.setdefault(suffix[n] if suffix[n] in shared else n, []).append(n)
    return groups


def plot_series(csv_path, png_path):
    data = dpio.read_csv(csv_path)
    names = list(data)
    if len(names) < 2 or len(data[names[0]]) == 0:
        print(f"{csv_path}: no rows to plot", file=sys.stderr)
        return False
    t_name, columns = names[0], names[1:]
    groups = panels(columns)
    ncols = 1 if len(groups) == 1 else 2 if len(groups) <= 6 else 3
    nrows = math.ceil(len(groups) / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(5.5 * ncols, 2.6 * nrows + 0.6),
                             sharex=True, squeeze=False)
    t = data[t_name]
    for ax, (title, cols) in zip(axes.flat, groups.items()):
        for c in cols:
            ax.plot(t, data[c], label=c, lw=1.2)
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3)
        if len(cols) > 1:
            ax.legend(fontsize=7, ncol=1 + len(cols) // 8)
    for ax in axes.flat[len(groups):]:
        ax.set_visible(False)
    for k, ax in enumerate(axes.flat[:len(groups)]):
        if k + ncols >= len(groups):  # the lowest panel of its column
            ax.set_xlabel(f"{t_name} [s]" if t_name in ("time", "t") else t_name)
            ax.xaxis.set_tick_params(labelbottom=True)
    fig.suptitle(os.path.basename(csv_path))
    fig.tight_layout()
    fig.savefig(png_path, dpi=110)
    plt.close(fig)
    return True


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir", help="run output folder")
    args = ap.parse_args(argv)
    written = []
    for stem in ("diagnostics", "probes", "bodies"):
        csv = os.path.join(args.dir, stem + ".csv")
        if not os.path.exists(csv):
            continue
        png = os.path.join(args.dir, stem + ".png")
        if plot_series(csv, png):
            written.append(png)
            print(png)
    if not written:
        print(f"{args.dir}: nothing to plot (no diagnostics.csv, probes.csv or bodies.csv "
              "with rows)", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
