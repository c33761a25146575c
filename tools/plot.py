#!/usr/bin/python3
"""Plot the CSV series of a deltaplus run against time.

    plot.py DIR

writes DIR/diagnostics.png from diagnostics.csv, and DIR/probes.png, DIR/bodies.png from
probes.csv, bodies.csv where present; prints the files written. Related columns share a
panel (see panels()).
"""
import argparse
import math
import os
import re
import sys
from collections import OrderedDict

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dpio  # noqa: E402


TITLES = {"p": "pressure [Pa]", "eta": "free-surface elevation [m]", "dt": "dt [s]"}


def panels(names, quantity_first=False):
    """{panel title: [columns]}. Components share a panel (momentum_x, momentum_y); so do
    columns of one quantity at several places: probes.csv names them <quantity>_<probe>
    (p_P1, p_P2), the other series <object>_<quantity> (kinetic_energy, total_energy)."""
    def key(n):
        m = re.fullmatch(r"(.+)_[xyz]", n)
        if m:
            return m.group(1)
        parts = re.split(r"[_.:]", n)
        return parts[0] if quantity_first else parts[-1]

    keys = {n: key(n) for n in names}
    shared = {k for k in keys.values() if list(keys.values()).count(k) > 1}
    groups = OrderedDict()
    for n in names:
        groups.setdefault(keys[n] if keys[n] in shared or quantity_first else n, []).append(n)
    return groups


def plot_series(csv_path, png_path, quantity_first=False):
    data = dpio.read_csv(csv_path)
    names = list(data)
    if len(names) < 2 or len(data[names[0]]) == 0:
        print(f"{csv_path}: no rows to plot", file=sys.stderr)
        return False
    t_name, columns = names[0], names[1:]
    groups = panels(columns, quantity_first)
    ncols = 1 if len(groups) == 1 else 2 if len(groups) <= 6 else 3
    nrows = math.ceil(len(groups) / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(5.5 * ncols, 2.6 * nrows + 0.6),
                             sharex=True, squeeze=False, layout="constrained")
    t = data[t_name]
    for ax, (title, cols) in zip(axes.flat, groups.items()):
        for c in cols:
            ax.plot(t, data[c], label=c, lw=1.2)
        single = f": {cols[0]}" if len(cols) == 1 and cols[0] != title else ""
        ax.set_title(TITLES.get(title, title) + single, fontsize=10)
        if not any(np.isfinite(data[c]).any() for c in cols):  # e.g. a probe still dry
            ax.text(0.5, 0.5, "no finite values", ha="center", va="center", transform=ax.transAxes)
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
        if plot_series(csv, png, quantity_first=stem == "probes"):
            written.append(png)
            print(png)
    if not written:
        print(f"{args.dir}: nothing to plot (no diagnostics.csv, probes.csv or bodies.csv "
              "with rows)", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
