#!/usr/bin/python3
"""PNG snapshots of a deltaplus run: one field drawn on the particles.

    snapshot.py DIR [--field pressure|velocity|density|vorticity|lambda]
                    [--which last|all] [--out SUBDIR] [--slice x|y|z]

writes DIR/SUBDIR/<field>_NNNNNN.png (SUBDIR: snapshots) for the last or every
DIR/particles_NNNNNN.vtp, and DIR/SUBDIR/bodies.png (the velocity of every moving body, u(t)
first, from DIR/bodies.csv) where the run has moving bodies. Ghosts are grey; in 3D a mid-plane slice one spacing thick is
drawn (normal y by default: the vertical x-z plane, as gravity is along z in 3D cases). Self-contained (numpy + matplotlib): the deltaplus binary embeds
this file and runs it from a temporary path. It also holds the one .vtp/.pvd reader of the
tools; dpio.py imports it from here.
Exit status: 0 done, 2 bad arguments or no data, 3 numpy or matplotlib missing.
"""
import argparse
import os
import re
import sys
import xml.etree.ElementTree as ET

EXIT_USAGE, EXIT_MISSING_MODULE = 2, 3

try:
    import numpy as np
except ImportError as e:  # the binary reports this instead of failing the run
    if __name__ == "__main__":
        print(f"numpy is not available to {sys.executable}: {e}", file=sys.stderr)
        sys.exit(EXIT_MISSING_MODULE)
    raise

VTK_TYPES = {"Float64": "<f8", "Float32": "<f4", "Int64": "<i8", "Int32": "<i4",
             "UInt64": "<u8", "UInt32": "<u4", "Int8": "i1", "UInt8": "u1"}


def read_vtp(path):
    """Read a .vtp written by deltaplus (appended raw binary) with numpy alone.

    Returns {"points": (N, 3) float64, "time": float or None,
             "arrays": {name: (N,) or (N, components)}, "field_data": {name: 1-D array}}.
    """
    with open(path, "rb") as f:
        raw = f.read()
    tag = raw.find(b"<AppendedData")
    if tag < 0:
        raise ValueError(f"{path}: no AppendedData section (not a deltaplus .vtp)")
    start = raw.index(b"_", raw.index(b">", tag)) + 1  # the blocks begin after the '_'
    root = ET.fromstring(raw[:tag] + b"</VTKFile>")
    if root.get("byte_order", "LittleEndian") != "LittleEndian" or root.get("compressor"):
        raise ValueError(f"{path}: only uncompressed little-endian files are supported")
    header = np.dtype("<u8" if root.get("header_type") == "UInt64" else "<u4")

    def block(da):
        if da.get("format") != "appended":
            raise ValueError(f"{path}: DataArray {da.get('Name')} is not in appended format")
        at = start + int(da.get("offset"))
        nbytes = int(np.frombuffer(raw, header, 1, at)[0])
        values = np.frombuffer(raw, np.dtype(VTK_TYPES[da.get("type")]),
                               nbytes // np.dtype(VTK_TYPES[da.get("type")]).itemsize,
                               at + header.itemsize)
        ncomp = int(da.get("NumberOfComponents", "1"))
        return values.reshape(-1, ncomp) if ncomp > 1 else values

    piece = root.find("PolyData/Piece")
    out = {"points": block(piece.find("Points/DataArray")).reshape(-1, 3),
           "arrays": {da.get("Name"): block(da) for da in piece.findall("PointData/DataArray")},
           "field_data": {da.get("Name"): block(da)
                          for da in root.findall("PolyData/FieldData/DataArray")}}
    t = out["field_data"].get("TimeValue")
    out["time"] = float(t[0]) if t is not None and len(t) else None
    return out


def read_pvd(path):
    """[(time, absolute path of the data set)] of a .pvd collection, in time order."""
    base = os.path.dirname(os.path.abspath(path))
    root = ET.parse(path).getroot()
    entries = [(float(ds.get("timestep")), os.path.join(base, ds.get("file")))
               for ds in root.iter("DataSet")]
    return sorted(entries, key=lambda e: e[0])


def particle_files(run_dir):
    """The particle files of a run in time order: from particles.pvd, else by file name."""
    pvd = os.path.join(run_dir, "particles.pvd")
    if os.path.exists(pvd):
        return [f for _, f in read_pvd(pvd) if os.path.exists(f)]
    names = sorted(n for n in os.listdir(run_dir) if re.fullmatch(r"particles_\d+\.vtp", n))
    return [os.path.join(run_dir, n) for n in names]


def particle_spacing(data, fluid):
    """Δx from the data: the lattice spacing written as ParticleSpacing, else the bounding
    box shared out among the particles."""
    dim = int(data["field_data"].get("Dimension", [2 if np.ptp(data["points"][:, 2]) == 0 else 3])[0])
    spacing = data["field_data"].get("ParticleSpacing")
    if spacing is not None and spacing[0] > 0:
        return float(spacing[0]), dim
    pts = data["points"][fluid if fluid.any() else slice(None)][:, :dim]
    extent = np.prod(np.maximum(np.ptp(pts, axis=0), 1e-300))
    return float((extent / max(len(pts), 1)) ** (1.0 / dim)), dim


FIELDS = {  # name: (label, unit)
    "pressure": ("pressure", "Pa"),
    "velocity": ("velocity magnitude", "m/s"),
    "density": ("density", "kg/m³"),
    "vorticity": ("vorticity", "1/s"),
    "lambda": ("λ (smallest eigenvalue of L⁻¹)", "–"),
}


def grid_vorticity(xy, vel, dx):
    """ω_z = ∂v/∂x − ∂u/∂y on a Δx grid of cell-averaged velocities, read back at the
    particles: a plotting estimate for files that carry no vorticity array. Differences are
    central inside the fluid, one-sided next to empty cells (free surface, walls)."""
    ij = np.rint((xy - xy.min(axis=0)) / dx).astype(np.int64)
    shape = tuple(ij.max(axis=0) + 1)
    flat = np.ravel_multi_index(ij.T, shape)
    count = np.bincount(flat, minlength=np.prod(shape)).reshape(shape)
    full = count > 0
    mean = [np.bincount(flat, vel[:, k], np.prod(shape)).reshape(shape) / np.maximum(count, 1)
            for k in (0, 1)]

    def derivative(f, axis):
        pad = [(1, 1) if a == axis else (0, 0) for a in range(2)]
        fp, vp = (np.moveaxis(np.pad(g, pad), axis, 0)[2:] for g in (f, full))
        fm, vm = (np.moveaxis(np.pad(g, pad), axis, 0)[:-2] for g in (f, full))
        f0 = np.moveaxis(f, axis, 0)
        d = np.where(vp & vm, (fp - fm) / (2 * dx),
                     np.where(vp, (fp - f0) / dx, np.where(vm, (f0 - fm) / dx, 0.0)))
        return np.moveaxis(d, 0, axis)

    omega = derivative(mean[1], 0) - derivative(mean[0], 1)
    return omega[ij[:, 0], ij[:, 1]]


def field_values(data, field, fluid, plane, dim, dx):
    """(values at the fluid particles, colour-bar label, title note, signed?) of `field`.
    plane = (a, b): the plotted axes; vorticity is its component along a × b (counter-
    clockwise positive as drawn), or |ω| where a 3D file holds only the magnitude."""
    arrays = data["arrays"]
    label = FIELDS[field][0]
    if field == "velocity":
        return np.linalg.norm(arrays["velocity"][fluid], axis=1), label, "", False
    if field == "vorticity":
        if "vorticity" not in arrays:
            pts, vel = data["points"][fluid][:, plane], arrays["velocity"][fluid][:, plane]
            return grid_vorticity(pts, vel, dx), label, " (grid estimate)", True
        w = arrays["vorticity"][fluid]
        if w.ndim == 2:
            normal = 3 - sum(plane)
            return (-1.0 if normal == 1 else 1.0) * w[:, normal], label, "", True  # x × z = −y
        if dim == 3:
            return w, "vorticity magnitude", "", False
        return w, label, "", True
    if field not in arrays:
        raise KeyError(f"the file has no '{field}' array (it has: {', '.join(arrays)})")
    return np.asarray(arrays[field][fluid], dtype=float), label, "", False


def render(vtp_path, field, out_path, plt, slice_normal="y"):
    data = read_vtp(vtp_path)
    pts = data["points"]
    kind = data["arrays"].get("kind", np.zeros(len(pts), np.uint8))
    fluid = kind == 0
    passive = data["arrays"].get("passive")
    if passive is not None:  # a refined run: the active particles of every level
        fluid &= passive == 0
    dx, dim = particle_spacing(data, fluid)
    keep = np.ones(len(pts), bool)
    plane, note = (0, 1), ""
    if dim == 3:  # a slice through the middle of the fluid
        n = "xyz".index(slice_normal)
        plane = tuple(k for k in range(3) if k != n)
        c = pts[:, n]
        mid = 0.5 * (c[fluid].min() + c[fluid].max()) if fluid.any() else 0.5 * (c.min() + c.max())
        keep = np.abs(c - mid) < dx
        note = f", slice {slice_normal} = {mid:.4g} m"
    values, label, how, signed = field_values(data, field, fluid & keep, plane, dim, dx)
    note = how + note
    unit, cmap = FIELDS[field][1], "RdBu_r" if signed else "viridis"
    from mpl_toolkits.axes_grid1 import make_axes_locatable

    fig, ax = plt.subplots(figsize=(8, 6), dpi=120)
    cax = make_axes_locatable(ax).append_axes("right", size="3%", pad=0.1)  # as tall as the plot
    xy = pts[:, plane]
    lo, hi = xy[keep].min(axis=0) - dx, xy[keep].max(axis=0) + dx
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_xlabel(f"{'xyz'[plane[0]]} [m]")
    ax.set_ylabel(f"{'xyz'[plane[1]]} [m]")
    fig.canvas.draw()  # fixes the axes box, so that data units convert to points
    side_px = abs(ax.transData.transform((dx, 0))[0] - ax.transData.transform((0, 0))[0])
    # Square markers of side Δx tile the lattice; one pixel more hides the seams that
    # snapping them to the pixel grid would leave.
    size = ((side_px + 1.0) * 72.0 / fig.dpi) ** 2

    for ghost_kind, grey in ((1, "0.7"), (2, "0.45")):  # walls light, bodies darker
        g = (kind == ghost_kind) & keep
        if g.any():
            ax.scatter(xy[g, 0], xy[g, 1], s=size, marker="s", linewidths=0, color=grey)
    if values.size:
        finite = values[np.isfinite(values)]
        if signed:  # symmetric limits, so that white is zero
            m = np.percentile(np.abs(finite), 99.5) if finite.size else 0.0
            vmin, vmax = (-m, m) if m > 0 else (-1.0, 1.0)
        else:  # robust limits: a few outliers must not wash out the field
            vmin, vmax = (np.percentile(finite, [0.5, 99.5]) if finite.size else (0.0, 1.0))
            if vmin == vmax:
                vmin, vmax = vmin - 0.5 * (abs(vmin) or 1.0), vmax + 0.5 * (abs(vmax) or 1.0)
        f = fluid & keep
        sizes = size
        h = data["arrays"].get("h")
        if h is not None and f.any():  # a refined run: each level's squares of its own Δx
            scale = h[f] / h[f].max()
            sizes = ((side_px * scale + 1.0) * 72.0 / fig.dpi) ** 2
        sc = ax.scatter(xy[f, 0], xy[f, 1], c=values, s=sizes, marker="s", linewidths=0,
                        cmap=cmap, vmin=vmin, vmax=vmax)
        fig.colorbar(sc, cax=cax, label=f"{label} [{unit}]", extend="both")
    else:
        cax.remove()
    t = data["time"]
    ax.set_title(f"{label}{note}, t = {t:.6g} s" if t is not None else f"{label}{note}")
    fig.savefig(out_path, bbox_inches="tight")
    plt.close(fig)


def render_bodies(run_dir, out_path, plt):
    """u(t) (and v, ω where they move) of every body of bodies.csv that moves; False if none."""
    path = os.path.join(run_dir, "bodies.csv")
    if not os.path.exists(path):
        return False
    with open(path) as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.shape[0] < 2:
        return False
    t = data[:, 0]
    series = []  # (label, values)
    for k, name in enumerate(names):
        for q, label in (("_u", "u [m/s]"), ("_v", "v [m/s]"), ("_omega", "ω [1/s]")):
            if name.endswith(q) and np.any(data[:, k] != 0.0):
                series.append((f"{name[:-len(q)]}: {label}", data[:, k]))
    if not series:
        return False
    fig, ax = plt.subplots(figsize=(8, 4), dpi=120)
    for label, values in series:
        ax.plot(t, values, label=label)
    ax.axhline(0.0, color="0.6", linewidth=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("body velocity")
    ax.set_title("moving bodies (bodies.csv)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.savefig(out_path, bbox_inches="tight")
    plt.close(fig)
    return True


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir", help="run output folder")
    ap.add_argument("--field", default="pressure", choices=sorted(FIELDS))
    ap.add_argument("--which", default="last", choices=["last", "all"])
    ap.add_argument("--out", default="snapshots", help="folder for the PNG files, relative to DIR (or absolute)")
    ap.add_argument("--slice", default="y", choices=["x", "y", "z"],
                    help="3D: the normal of the mid-plane slice drawn (default y: the x-z plane, "
                         "vertical when gravity is along z)")
    args = ap.parse_args(argv)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        print(f"matplotlib is not available to {sys.executable}: {e}", file=sys.stderr)
        return EXIT_MISSING_MODULE
    if not os.path.isdir(args.dir):
        print(f"{args.dir}: no such folder", file=sys.stderr)
        return EXIT_USAGE
    files = particle_files(args.dir)
    if not files:
        print(f"{args.dir}: no particles_*.vtp files", file=sys.stderr)
        return EXIT_USAGE
    if args.which == "last":
        files = files[-1:]
    out_dir = os.path.join(args.dir, args.out)
    os.makedirs(out_dir, exist_ok=True)
    for f in files:
        m = re.search(r"(\d+)\.vtp$", os.path.basename(f))
        number = m.group(1) if m else os.path.splitext(os.path.basename(f))[0]
        out = os.path.join(out_dir, f"{args.field}_{number}.png")
        try:
            render(f, args.field, out, plt, args.slice)
        except (KeyError, ValueError, OSError) as e:
            print(f"{f}: {e}", file=sys.stderr)
            return EXIT_USAGE
        print(out)
    out = os.path.join(out_dir, "bodies.png")
    if render_bodies(args.dir, out, plt):
        print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
