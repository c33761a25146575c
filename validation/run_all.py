"""`make validate`: every validation script in this folder, one after the other."""
import glob
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    extra = sys.argv[1:]
    failed = []
    scripts = sorted(p for p in glob.glob(os.path.join(HERE, "*.py"))
                     if os.path.basename(p) not in ("run_all.py", "common.py"))
    for script in scripts:
        print(f"== {os.path.basename(script)}", flush=True)
        if subprocess.run([sys.executable, script] + extra).returncode != 0:
            failed.append(os.path.basename(script))
    print(f"{len(scripts) - len(failed)} passed, {len(failed)} failed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
