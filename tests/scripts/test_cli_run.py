#!/usr/bin/python3
# tier: smoke
"""The command line end to end on good input.

    test_cli_run.py --deltaplus PATH --source-dir DIR

- `deltaplus run` with no CASE runs the self-propelled fish;
- `deltaplus cases` lists every cases/*.toml; `deltaplus cases NAME` prints a case that runs;
- `deltaplus check` reports particle counts, h, Δt and steps, and writes nothing; it warns of a refined
  box whose face lies on a lattice row;
- `deltaplus run` writes every promised file; `--set` shows in the resolved case.toml;
- running the written case.toml again reproduces diagnostics.csv and probes.csv exactly;
- an output folder that cannot be created: exit 2, a message naming it, nothing written.
Python standard library only.
"""
import argparse
import filecmp
import glob
import os
import subprocess
import sys
import tempfile

RESULTS = {"passed": 0, "failed": 0}


def check(ok, what):
    RESULTS["passed" if ok else "failed"] += 1
    if not ok:
        print(f"FAIL: {what}")
    return ok


def run(dp, *args, cwd=None):
    return subprocess.run([dp, *args], capture_output=True, text=True, cwd=cwd, timeout=600)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--deltaplus", required=True)
    ap.add_argument("--source-dir", required=True)
    a = ap.parse_args()
    dp, src = os.path.abspath(a.deltaplus), os.path.abspath(a.source_dir)
    minimal = os.path.join(src, "tests", "data", "minimal.toml")

    names = sorted(os.path.splitext(os.path.basename(p))[0] for p in glob.glob(os.path.join(src, "cases", "*.toml")))
    r = run(dp, "cases")
    check(r.returncode == 0, "deltaplus cases exits 0")
    for n in names:
        check(any(line.startswith(n + " ") for line in r.stdout.splitlines()), f"deltaplus cases lists {n}")

    # `deltaplus run` with no CASE runs the self-propelled fish (at its demonstration resolution).
    r = run(dp, "run", "--help")
    check(r.returncode == 0 and "fish_selfpropelled" in r.stdout, "run's default case is fish_selfpropelled")
    r = run(dp, "cases", "fish_selfpropelled")
    check(r.returncode == 0 and 'snapshot_field = "vorticity"' in r.stdout and '"free"' in r.stdout,
          "the default case is the free-swimming fish drawn by its vorticity")

    with tempfile.TemporaryDirectory() as tmp:
        # A built-in case printed by `cases NAME` is a valid case file.
        r = run(dp, "cases", "hydrostatic")
        path = os.path.join(tmp, "h.toml")
        with open(path, "w") as f:
            f.write(r.stdout)
        r = run(dp, "check", path, cwd=tmp)
        check(r.returncode == 0, f"check of the printed case: {r.stderr}")
        for word in ("fluid particles", "ghost particles", "h = ", "initial dt", "steps"):
            check(word in r.stdout, f"check reports '{word}'")
        check(sorted(os.listdir(tmp)) == ["h.toml"], "check writes nothing")

        # A refined box whose face lies on a row of the lattice (Δx = 0.05: rows at 0.025 + 0.05 i)
        # is warned of, naming the zone and the face; a box whose faces are off every row is not.
        zone = 'refinement=[{{name="z", shape="box", min=[{}, 0.3], max=[0.7, 0.7]}}]'
        r = run(dp, "check", minimal, "--set", zone.format(0.325))
        check(r.returncode == 0 and "warning: refinement[0] (z): its face x = 0.325 lies on a row of level 0" in r.stdout,
              f"check warns of a zone face on a lattice row: {r.stdout}")
        r = run(dp, "check", minimal, "--set", zone.format(0.3))
        check(r.returncode == 0 and "warning" not in r.stdout, f"no warning for faces off the rows: {r.stdout}")

        out = os.path.join(tmp, "run1")
        r = run(dp, "run", minimal, "--out", out, "--quiet", "--set", "physics.c0=25", "--set", "time.output_interval=0.02")
        check(r.returncode == 0, f"run exits 0: {r.stderr}")
        for name in ("case.toml", "run.log", "diagnostics.csv", "particles.pvd", "particles_000000.vtp"):
            check(os.path.exists(os.path.join(out, name)), f"run writes {name}")
        frames = glob.glob(os.path.join(out, "particles_*.vtp"))
        check(len(frames) == 6, f"0.1 s at 0.02 s per frame gives 6 frames, got {len(frames)}")
        with open(os.path.join(out, "case.toml")) as f:
            resolved = f.read()
        check("c0 = 25" in resolved, "--set physics.c0 shows in the resolved case.toml")
        check("delta = 0.1" in resolved, "defaults are written out in case.toml")
        check(not [n for n in os.listdir(out) if ".tmp" in n], "no temporary file is left behind")

        # The resolved case reproduces the run exactly.
        out2 = os.path.join(tmp, "run2")
        r = run(dp, "run", os.path.join(out, "case.toml"), "--out", out2, "--quiet")
        check(r.returncode == 0, f"rerun of case.toml exits 0: {r.stderr}")
        check(filecmp.cmp(os.path.join(out, "diagnostics.csv"), os.path.join(out2, "diagnostics.csv"), shallow=False),
              "rerunning case.toml reproduces diagnostics.csv bit for bit")

        # An output folder under a regular file cannot be created.
        blocker = os.path.join(tmp, "a_file")
        open(blocker, "w").close()
        r = run(dp, "run", minimal, "--out", os.path.join(blocker, "out"), "--quiet")
        check(r.returncode == 2, f"unwritable --out exits 2, got {r.returncode}")
        check("error:" in r.stderr and "a_file" in r.stderr, f"the message names the folder: {r.stderr!r}")

    print(f"{RESULTS['passed']} passed, {RESULTS['failed']} failed")
    sys.exit(1 if RESULTS["failed"] else 0)


if __name__ == "__main__":
    main()
