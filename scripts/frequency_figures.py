"""The series of the critical-frequency figures (scripts/reproduce_frequency.sh) as the
CSV `magchain chart` draws (series,style,x,y,y_low,y_high), from the outputs of
`magchain theory --csv`, `magchain sweep --csv` and `chain_friction --csv` in a folder.

  frequency_figures.py fig5 DIR    fig5.csv on stdout
  frequency_figures.py fig6 DIR    fig6.csv on stdout (DIR/time_units.txt: eta, time unit)
  frequency_figures.py fig5-table DIR | fig6-table DIR    the numbers, as a table
"""
import csv
import math
import os
import sys

# The SPH brackets of docs/validation.md ("Critical frequency against Eq. 27", box
# 18 x 6 x 18 at dx = a/2, measured at commit 370fee3), as w_c / w_c(Eq. 27); not re-run here.
SPH_BRACKETS = {4: (1.4000, 1.4875), 5: (1.4000, 1.4875), 6: (1.3000, 1.4000)}
SPH_LABEL = "SPH box 18x6x18 dx=a/2 1 rotation a trial (docs/validation.md bracket)"
# The convergence cases (scripts/sph_convergence.sh), one row each, as
# docs/validation.md's "SPH convergence" table lists them.
SPH_CONVERGENCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "data",
                               "sph_wc_brackets.csv")


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def theory(d):
    return {int(r["N"]): {k: float(v) for k, v in r.items() if k != "N"} for r in rows(d + "/theory.csv")}


def sweep(path):
    out = {}
    for r in rows(path):
        if r.get("ratio_lo", "") == "":
            continue
        eq27 = float(r["wc_eq27"])
        out[int(r["N"])] = (float(r["wc_sim"]), float(r["ratio_lo"]) * eq27, float(r["ratio_hi"]) * eq27)
    return out


def all_pairs_torque_factor(n):
    """Magnetic torque of every pair of a straight chain over Eq. 12's (N - 1 neighbour
    pairs): a pair k spacings apart has k^-4 of the force at k times the lever."""
    return sum((n - k) / k ** 3 for k in range(1, n)) / (n - 1)


def fig5(d):
    th = theory(d)
    out = ["series,style,x,y,y_low,y_high"]

    def line(label, pts):
        out.extend(f"{label},line,{n},{y:.10g},," for n, y in pts)

    def points(label, pts):
        out.extend(f"{label},points,{n},{y:.10g},{lo:.10g},{hi:.10g}" for n, (y, lo, hi) in pts)

    ns = sorted(th)
    line("Eq. 27 (paper: drag + lubrication)", [(n, th[n]["eq27"]) for n in ns])
    line("Eq. 21 (drag only)", [(n, th[n]["eq21"]) for n in ns])
    line("Eq. 33 (Franke et al.)", [(n, th[n]["eq33"]) for n in ns])
    line("Eq. 34 (Gao et al.)", [(n, th[n]["eq34"]) for n in ns])
    line("Eq. 35 (Petousis et al.)", [(n, th[n]["eq35"]) for n in ns])
    cf = {int(r["N"]): float(r["free_over_eq25"]) for r in rows(d + "/chain_friction.csv")}
    line("rigid chain: multiblob friction + torque of all pairs",
         [(n, th[n]["eq27"] / cf[n] * all_pairs_torque_factor(n)) for n in sorted(cf)])
    line("rigid chain: multiblob friction + Eq. 12 torque (end beads)",
         [(n, th[n]["eq27"] / cf[n]) for n in sorted(cf)])
    st, rp = sweep(d + "/sweep_stokes.csv"), sweep(d + "/sweep_rpy.csv")
    points("stokes model (free-draining) sweep bracket", sorted(st.items()))
    points("rpy model (RPY + near field) sweep bracket", sorted(rp.items()))
    points(SPH_LABEL, [(n, (0.5 * (lo + hi) * th[n]["eq27"], lo * th[n]["eq27"], hi * th[n]["eq27"]))
                       for n, (lo, hi) in sorted(SPH_BRACKETS.items())])
    # Each convergence case beside the others of its N, 0.08 apart so that their bars show.
    drawn = {}
    for r in rows(SPH_CONVERGENCE) if os.path.exists(SPH_CONVERGENCE) else []:
        n, lo, hi = int(r["N"]), float(r["ratio_lo"]), float(r["ratio_hi"])
        drawn[n] = drawn.get(n, 0) + 1
        x = n + 0.08 * drawn[n]
        label = "SPH N=%d box %s dx=a/%g %g rotation(s) a trial (drawn at N %+.2f)" % (
            n, r["box"].replace(" ", ""), round(1 / float(r["dx"]), 3), float(r["rotations"]), 0.08 * drawn[n])
        points(label, [(x, (0.5 * (lo + hi) * th[n]["eq27"], lo * th[n]["eq27"], hi * th[n]["eq27"]))])
    return out


def time_units(d):
    out = []
    with open(d + "/time_units.txt") as f:
        for line in f:
            eta, unit = line.split()
            out.append((float(eta), float(unit)))
    return out


def fig6(d):
    th, rp = theory(d), sweep(d + "/sweep_rpy.csv")
    out = ["series,style,x,y,y_low,y_high"]
    hz = lambda w, unit: w / (2 * math.pi * unit)
    for eta, unit in time_units(d):
        tag = f"eta = {eta * 1e3:g} mPa s"
        out.extend(f"Eq. 27 {tag},line,{n},{hz(th[n]['eq27'], unit):.10g},," for n in sorted(th))
        out.extend(f"Eq. 21 {tag},line,{n},{hz(th[n]['eq21'], unit):.10g},," for n in sorted(th))
        out.extend(f"rpy model {tag},points,{n},{hz(y, unit):.10g},{hz(lo, unit):.10g},{hz(hi, unit):.10g}"
                   for n, (y, lo, hi) in sorted(rp.items()))
    return out


def table(d, name):
    """The chart's series as a table: one column per series, one row per N."""
    series, order = {}, []
    for r in rows(f"{d}/{name}.csv"):
        if r["series"] not in series:
            series[r["series"]] = {}
            order.append(r["series"])
        series[r["series"]][int(float(r["x"]))] = float(r["y"])
    ns = sorted({n for s in series.values() for n in s})
    for i, s in enumerate(order):
        print(f"  [{i}] {s}")
    print("N    " + " ".join(f"{'[' + str(i) + ']':>11}" for i in range(len(order))))
    for n in ns:
        print(f"{n:<4} " + " ".join(f"{series[s][n]:>11.5g}" if n in series[s] else f"{'-':>11}" for s in order))


def main():
    what, d = sys.argv[1], sys.argv[2]
    if what == "fig5":
        print("\n".join(fig5(d)))
    elif what == "fig6":
        print("\n".join(fig6(d)))
    elif what in ("fig5-table", "fig6-table"):
        table(d, what.split("-")[0])
    else:
        sys.exit("usage: frequency_figures.py fig5|fig6|fig5-table|fig6-table DIR")


if __name__ == "__main__":
    main()
