#!/usr/bin/env bash
# The critical-frequency figures of scripts/reproduce.sh (fig5, fig6; see there): runs the
# commands that give each series, assembles the chart's CSV (scripts/frequency_figures.py)
# and draws it with `magchain chart`.
set -euo pipefail
cd "$(dirname "$0")/.."
figure="$1"
shift
py=python3
[ -x /usr/bin/python3 ] && py=/usr/bin/python3

MAGCHAIN_BUILD_TARGET=magchain bash scripts/build.sh >/dev/null
bin=build/app/magchain
outdir=out/reproduce/$figure
mkdir -p "$outdir"
total_start=$(date +%s)

# Wall time of a command, in s, on stderr.
timed() {
  local label=$1 start
  shift
  start=$(date +%s%N)
  "$@"
  awk -v ns=$(( $(date +%s%N) - start )) -v f="$figure" -v l="$label" \
    'BEGIN { printf "%s: %s: %.1f s\n", f, l, ns / 1e9 }' >&2
}

if [ "$figure" = "fig5" ]; then
  MAGCHAIN_BUILD_TARGET=chain_friction bash scripts/build.sh >/dev/null
  "$bin" theory fig5_sweep --csv --n-min 2 --n-max 11 > "$outdir/theory.csv"
  gap=$("$bin" theory fig5_sweep --n-min 2 --n-max 2 |
        sed -n 's/.*equilibrium gap s = \([0-9.eE+-]*\) a.*/\1/p')
  timed "stokes sweep N = 4..11" "$bin" sweep fig5_sweep --n 4..11 --csv > "$outdir/sweep_stokes.csv"
  timed "rpy sweep N = 4..11" "$bin" sweep fig5_sweep --n 4..11 --csv --set fluid.model=rpy \
    > "$outdir/sweep_rpy.csv"
  timed "multiblob chain friction (gap $gap a, 162 blobs a bead)" \
    build/bench/chain_friction --csv --nmax 11 --level 2 --gap "$gap" > "$outdir/chain_friction.csv"
  "$py" scripts/frequency_figures.py fig5 "$outdir" > "$outdir/fig5.csv"
  "$bin" chart "$outdir/fig5.csv" --plot "$outdir/fig5.png" --plot-size 1600x1000 --log-y --y-top 1 \
    --integer-x --y-label "w_c (dimensionless)" \
    --title "Fig. 5: critical frequency against N (F0 = 1.63, eta = 0.2, gap $gap a)"
elif [ "$figure" = "fig6" ]; then
  etas=("$@")
  [ ${#etas[@]} -eq 0 ] && etas=(1e-3 4e-3 1e-2)
  "$bin" theory sec5_experiment --csv --n-min 4 --n-max 11 > "$outdir/theory.csv"
  timed "rpy sweep N = 4..11" "$bin" sweep sec5_experiment --n 4..11 --csv \
    --set fluid.model=rpy > "$outdir/sweep_rpy.csv"
  : > "$outdir/time_units.txt"
  for eta in "${etas[@]}"; do
    unit=$("$bin" theory sec5_experiment --n-min 4 --n-max 4 --set "units.eta=$eta" |
           sed -n 's/.*one time unit = \([0-9.eE+-]*\) s.*/\1/p')
    if [ -z "$unit" ]; then
      echo "fig6: no time unit for units.eta = $eta (see magchain theory sec5_experiment)" >&2
      exit 2
    fi
    echo "$eta $unit" >> "$outdir/time_units.txt"
  done
  "$py" scripts/frequency_figures.py fig6 "$outdir" > "$outdir/fig6.csv"
  "$bin" chart "$outdir/fig6.csv" --plot "$outdir/fig6.png" --plot-size 1600x1000 --log-y --y-top 500 \
    --integer-x --y-label "critical frequency f_c [Hz]" \
    --title "Sec. V experiment: B0 = 15 mT, a = 0.5 um, chi = 1.4, f = 0.65"
else
  echo "usage: scripts/reproduce_frequency.sh fig5 | fig6 [ETA ...]" >&2
  exit 2
fi
"$py" scripts/frequency_figures.py "$figure-table" "$outdir"
echo "$figure: total wall time $(( $(date +%s) - total_start )) s; $outdir/$figure.csv, $outdir/$figure.png"
