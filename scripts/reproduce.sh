#!/usr/bin/env bash
# Reproduces a figure of the paper and prints its numbers.
#   scripts/reproduce.sh fig3 [--frames]
#     The N = 7 chain at 0.4, 0.8, 1.6 and 3.2 w_c (Eq. 27) on the reduced box of
#     assets/scenarios/sph_fig3_*.toml. Writes out/reproduce/fig3/theta_<w>w.csv (t,
#     field angle, central angle theta, chain lag, fragments: the data of Fig. 3), each
#     run's outputs in out/reproduce/fig3/<w>w/, and prints per run the wall time, the
#     steady central angle and chain lag against Eq. 20 (below w_c) or the breakups and
#     re-attachments (above). --frames also renders each run's Fig. 2 frames. Then draws
#     theta(t) of the four runs on one chart: out/reproduce/fig3/fig3.png.
#   scripts/reproduce.sh fig2 | fig4
#     Fig. 2's three panels and Fig. 4's A-E strip as PNG figures from the fig3 runs
#     (made first when missing): scripts/reproduce_pictures.sh.
#   scripts/reproduce.sh fig5
#     w_c(N), N = 2..11, at the paper's Sec. IV parameters (assets/scenarios/fig5_sweep):
#     Eqs. 21, 27, 33, 34, 35 as lines; the stokes and rpy models' sweeps (N = 4..11) as
#     points with their brackets; the SPH brackets docs/validation.md lists and
#     docs/data/sph_wc_brackets.csv holds (not re-run: hours of CPU,
#     scripts/sph_convergence.sh); and the straight rigid chain of the multiblob's exact Stokes friction
#     (bench/chain_friction, beads free to spin) with the magnetic torque of all pairs and
#     with Eq. 12's (end beads). Writes out/reproduce/fig5/fig5.csv (the chart's series,
#     `magchain chart` format) and fig5.png, and the inputs next to them. About 5 minutes.
#   scripts/reproduce.sh fig6 [ETA ...]
#     The Sec. V experiment (B0 = 15 mT, a = 0.5 um, chi = 1.4, f = 0.65;
#     assets/scenarios/sec5_experiment) as critical frequency in Hz against N = 4..11 for
#     the viscosities ETA in Pa s (default 1e-3, water, and 4e-3 and 1e-2, dextran-like
#     solutions): Eq. 27, Eq. 21 and the rpy model's sweep. Writes out/reproduce/fig6/
#     fig6.csv and fig6.png. About 1 minute.
set -euo pipefail
cd "$(dirname "$0")/.."

figure="${1:-}"
shift || true
py=python3
[ -x /usr/bin/python3 ] && py=/usr/bin/python3
case "$figure" in
  fig3) ;;
  fig2 | fig4) exec bash scripts/reproduce_pictures.sh "$figure" ;;
  fig5) exec bash scripts/reproduce_frequency.sh fig5 "$@" ;;
  fig6) exec bash scripts/reproduce_frequency.sh fig6 "$@" ;;
  *)
    echo "usage: scripts/reproduce.sh fig2 | fig3 [--frames] | fig4 | fig5 | fig6 [ETA ...]" >&2
    exit 2
    ;;
esac
frames="--no-frames"
if [ "${1:-}" = "--frames" ]; then frames="--frames"; fi

bash scripts/build.sh >/dev/null
bin=build/app/magchain
outdir=out/reproduce/fig3
mkdir -p "$outdir"

total_start=$(date +%s)
for w in 0.4 0.8 1.6 3.2; do
  run_dir="$outdir/${w}w"
  start=$(date +%s)
  "$bin" run "sph_fig3_${w}w" --out "$run_dir" $frames
  wall=$(( $(date +%s) - start ))
  # theta(t): the columns of Fig. 3 from the run's series.
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i;
                     print "t,field_angle,central_angle,chain_lag,fragments"; next }
           { print $c["t"] "," $c["field_angle"] "," $c["central_angle"] "," $c["chain_lag"] "," $c["fragments"] }' \
    "$run_dir/series.csv" > "$outdir/theta_${w}w.csv"
  "$py" - "$run_dir" "$w" "$wall" <<'EOF'
import csv, json, math, sys
run_dir, w, wall = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
s = json.load(open(run_dir + "/summary.json"))
rows = list(csv.DictReader(open(run_dir + "/series.csv")))
deg = 180 / math.pi
line = f"{w:.1f} w_c: {s['steps']} steps, wall {wall:.0f} s"
if not s["broke"]:
    # Steady values: the mean over the last quarter of the run, and their spread.
    tail = rows[3 * len(rows) // 4:]
    th = [float(r["central_angle"]) for r in tail]
    lag = [float(r["chain_lag"]) for r in tail]
    eq20 = 0.5 * math.asin(w) if w < 1 else float("nan")
    line += (f"; followed the field: central angle {deg * sum(th) / len(th):.2f} deg"
             f" (spread {deg * (max(th) - min(th)):.2f}), chain lag {deg * sum(lag) / len(lag):.2f} deg"
             f" (spread {deg * (max(lag) - min(lag)):.2f}), Eq. 20 lag {deg * eq20:.2f} deg,"
             f" below pi/4: {max(th) < math.pi / 4}")
else:
    line += (f"; broke at t = {s['first_breakup_time']:.1f} (bond {s['first_breakup_bond']} of"
             f" {s['N'] - 1}, central: {s['first_breakup_central']}), {s['breakups']} breakups,"
             f" {s['reattachments']} re-attachments")
    th = [float(r["central_angle"]) for r in rows if r["fragments"] == "1"]
    th = [x for x in th if math.isfinite(x)]
    if th:
        line += f"; largest central angle of the whole chain {deg * max(th):.1f} deg (theta_c 54.74)"
print(line, flush=True)
EOF
done
echo "fig3: total wall time $(( $(date +%s) - total_start )) s; theta(t) in $outdir/theta_*.csv"
bash scripts/reproduce_pictures.sh fig3 "$outdir"
