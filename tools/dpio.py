#!/usr/bin/python3
"""Readers for deltaplus output, numpy only: particle files (.vtp), the collection
(particles.pvd) and the CSV series (diagnostics.csv, probes.csv, bodies.csv).

    import sys; sys.path.insert(0, "<repo>/tools"); import dpio
    run = dpio.read_run("out/dam_break")          # [(time, vtp path)]
    d = dpio.read_vtp(run[-1][1]); d["arrays"]["pressure"], d["points"], d["time"]
    diag = dpio.read_csv("out/dam_break/diagnostics.csv"); diag["time"]

The .vtp/.pvd reader lives in snapshot.py (which must stay self-contained, as the binary
embeds it); it is imported from there by path so the code exists once.
"""
import importlib.util
import os

import numpy as np

_spec = importlib.util.spec_from_file_location(
    "deltaplus_snapshot", os.path.join(os.path.dirname(os.path.abspath(__file__)), "snapshot.py"))
_snapshot = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_snapshot)

read_vtp = _snapshot.read_vtp          # path -> {"points", "time", "arrays", "field_data"}
read_pvd = _snapshot.read_pvd          # path -> [(time, absolute vtp path)]
particle_files = _snapshot.particle_files


def read_run(run_dir):
    """[(time, vtp path)] of a run folder, from its particles.pvd."""
    return read_pvd(os.path.join(run_dir, "particles.pvd"))


def read_csv(path):
    """A CSV series as {column name: float64 array}, in header order. A torn last line
    (a run killed mid-write) is ignored, as the solver's resume does."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    lines = text.split("\n")
    header = lines[0].split(",")
    rows = [line for line in lines[1:-1] if line]  # lines[-1]: "" or a torn row
    values = (np.loadtxt(rows, delimiter=",", ndmin=2, dtype=float) if rows
              else np.empty((0, len(header))))
    if values.shape[1] != len(header):
        raise ValueError(f"{path}: {values.shape[1]} values a row for {len(header)} columns")
    return {name: values[:, k] for k, name in enumerate(header)}
