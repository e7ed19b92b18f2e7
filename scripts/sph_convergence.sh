#!/usr/bin/env bash
# The SPH critical frequency of the N = 4 chain against resolution, box and rotations per
# trial (docs/validation.md, "SPH convergence"): four bisection sweeps of the sph_sweep
# scenario between 1.35 and 1.55 times Eq. 27, to brackets 2 % wide, in two lanes of one
# core each (about an hour and a quarter on 2 cores):
#   lane 1: 18 x 6 x 18 at dx = a/2, 1 rotation a trial; the same, 2 rotations a trial
#           (the bias of breaking within one rotation); 27 x 9 x 27 at dx = a/2, 1 rotation
#   lane 2: 18 x 6 x 18 at dx = a/3, 1 rotation
# Each sweep records its trials in DIR/<case>/ (magchain sweep --out: resumable, rerun the
# script to continue a case cut off) and its CPU time in DIR/<case>.time; then
# scripts/sph_convergence.py DIR writes the table (Markdown) and DIR/sph_wc_brackets.csv,
# the file docs/data/sph_wc_brackets.csv is a copy of (the Fig. 5 chart reads it).
#   scripts/sph_convergence.sh [DIR] [MAGCHAIN]    (default out/sph_convergence, build/app/magchain)
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-out/sph_convergence}
bin=$(realpath "${2:-build/app/magchain}")
mkdir -p "$dir"
common=(--n 4 --tol 0.02 --lo 1.35 --hi 1.55 --threads 1 --set fluid.threads=1 --csv)
one() {
  local name=$1
  shift
  local rec=(--out "$dir/$name")
  [ -f "$dir/$name/sweep.json" ] && rec=(--resume "$dir/$name")
  local TIMEFORMAT="%R %U %S"  # wall, user and system seconds
  { time "$bin" sweep sph_sweep "${common[@]}" "$@" "${rec[@]}" >"$dir/$name.csv" \
    2>"$dir/$name.err"; } 2>>"$dir/$name.time"
}
lane1() {
  one 18x6x18_a2_r1 --rotations 1
  one 18x6x18_a2_r2 --rotations 2
  one 27x9x27_a2_r1 --rotations 1 --set box.lx=27 --set box.ly=9 --set box.lz=27
}
lane2() {
  one 18x6x18_a3_r1 --rotations 1 --set fluid.dx=0.3333333333333333
}
lane1 &
lane2 &
wait
/usr/bin/python3 scripts/sph_convergence.py "$dir"
