#!/usr/bin/python3
"""The table of scripts/sph_convergence.sh's sweeps: for each case recorded in DIR (a
`magchain sweep --out` folder), the box, dx, rotations a trial, the bracket of w_c over
Eq. 27's, the trials in the order they ran, and the CPU and wall time the sweep took.

  scripts/sph_convergence.py DIR     Markdown on stdout; DIR/sph_wc_brackets.csv

The CSV (one row per case) is what docs/data/sph_wc_brackets.csv holds and the Fig. 5
chart (scripts/frequency_figures.py) draws as error bars.
"""
import csv
import json
import os
import sys


def case(path):
    rec = json.load(open(os.path.join(path, "sweep.json")))
    p, sw = rec["params"], rec["sweep"]
    with open(os.path.join(path, "table.csv")) as f:
        rows = [r for r in csv.DictReader(f) if r.get("ratio_lo", "") != ""]
    if not rows:
        return None
    row = rows[0]
    trials = [json.loads(line) for line in open(os.path.join(path, "trials.jsonl")) if line.strip()]
    wall = user = 0.0
    times = path.rstrip("/") + ".time"
    if os.path.exists(times):  # one "wall user sys" line per run (a resumed sweep adds one)
        for line in open(times):
            parts = line.split()
            if len(parts) == 3:
                wall += float(parts[0])
                user += float(parts[1]) + float(parts[2])
    dx = p["fluid.dx"]
    sites = round(p["box.lx"] / dx) * round(p["box.ly"] / dx) * round(p["box.lz"] / dx)
    return {
        "case": os.path.basename(path.rstrip("/")),
        "N": int(row["N"]),
        "box": "%g x %g x %g" % (p["box.lx"], p["box.ly"], p["box.lz"]),
        "dx": dx,
        "sites": sites,
        "rotations": sw["rotations"],
        "ratio_lo": float(row["ratio_lo"]),
        "ratio_hi": float(row["ratio_hi"]),
        "trials": "; ".join("%.4f %s (%.0f s)" % (t["ratio"], "breaks" if t["broke"] else "follows", t["wall_s"])
                            for t in trials),
        "trial_wall_s": sum(t["wall_s"] for t in trials),
        "cpu_s": user,
        "wall_s": wall,
    }


def main():
    d = sys.argv[1]
    cases = [c for c in (case(os.path.join(d, n)) for n in sorted(os.listdir(d))
                         if os.path.exists(os.path.join(d, n, "sweep.json"))) if c]
    cols = ["case", "N", "box", "dx", "sites", "rotations", "ratio_lo", "ratio_hi", "cpu_s", "wall_s"]
    with open(os.path.join(d, "sph_wc_brackets.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for c in cases:
            w.writerow([c[k] if not isinstance(c[k], float) else "%.6g" % c[k] for k in cols])
    print("| N | box | dx | lattice sites | rotations a trial | w_c / w_c(Eq. 27) | trials (omega / w_c(Eq. 27), wall) "
          "| CPU, wall |")
    print("|---|---|---|---|---|---|---|---|")
    for c in cases:
        print("| %d | %s | a/%g | %d | %g | [%.4f, %.4f] | %s | %.0f s, %.0f s |"
              % (c["N"], c["box"], round(1 / c["dx"], 3), c["sites"], c["rotations"], c["ratio_lo"], c["ratio_hi"],
                 c["trials"], c["cpu_s"], c["wall_s"]))


if __name__ == "__main__":
    main()
