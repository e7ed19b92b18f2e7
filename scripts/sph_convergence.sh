#!/usr/bin/env bash
# The SPH critical frequency of the N = 4 chain (and N = 5) against resolution, box and
# rotations per trial (docs/validation.md, "SPH convergence"): seven bisection sweeps of the
# sph_sweep scenario in two lanes of one core each (about 5.3 hours of CPU, 2.7 hours on 2
# cores):
#   lane 1: 18 x 6 x 18 at dx = a/2, 1 rotation a trial; the same, 2 rotations a trial
#           (the bias of breaking within one rotation); 27 x 9 x 27 at dx = a/2, 1 and 2
#           rotations a trial; N = 5 in the small box, 2 rotations a trial
#   lane 2: 18 x 6 x 18 at dx = a/3, 1 and 2 rotations a trial
# The 1-rotation sweeps and the small box's 2-rotation sweep bisect [1.35, 1.55] x Eq. 27 to
# brackets 2 % wide. The other 2-rotation sweeps start from their 1-rotation bracket's upper
# end (a chain that breaks within one rotation breaks within two, at the same step: the runs
# are deterministic) and a lower end below the small box's 2-rotation bracket, and stop
# at 3 %: two bisections, four trials of up to 2 rotations each, instead of five. N = 5
# starts from the upper end of its 1-rotation bracket of docs/validation.md's SPH sweep
# (1.4875) and 1.3, and stops at 4 % (two bisections).
# Each sweep records its trials in DIR/<case>/ (magchain sweep --out: resumable, rerun the
# script to continue a case cut off; a finished case returns at once) and its CPU time in
# DIR/<case>.time; then scripts/sph_convergence.py DIR writes the table (Markdown) and
# DIR/sph_wc_brackets.csv, the file docs/data/sph_wc_brackets.csv is a copy of (the Fig. 5
# chart reads it).
#   scripts/sph_convergence.sh [DIR] [MAGCHAIN]    (default out/sph_convergence, build/app/magchain)
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-out/sph_convergence}
bin=$(realpath "${2:-build/app/magchain}")
mkdir -p "$dir"
common=(--threads 1 --set fluid.threads=1 --csv)
wide=(--n 4 --tol 0.02 --lo 1.35 --hi 1.55)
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
  local big=(--set box.lx=27 --set box.ly=9 --set box.lz=27)
  one 18x6x18_a2_r1 --rotations 1 "${wide[@]}"
  one 18x6x18_a2_r2 --rotations 2 "${wide[@]}"
  one 27x9x27_a2_r1 --rotations 1 "${wide[@]}" "${big[@]}"
  one 27x9x27_a2_r2 --n 4 --rotations 2 --tol 0.03 --lo 1.3 --hi 1.45 "${big[@]}"
  one 18x6x18_a2_r2_n5 --n 5 --rotations 2 --tol 0.04 --lo 1.3 --hi 1.4875
}
lane2() {
  local fine=(--set fluid.dx=0.3333333333333333)
  one 18x6x18_a3_r1 --rotations 1 "${wide[@]}" "${fine[@]}"
  one 18x6x18_a3_r2 --n 4 --rotations 2 --tol 0.03 --lo 1.35 --hi 1.5 "${fine[@]}"
}
lane1 &
lane2 &
wait
/usr/bin/python3 scripts/sph_convergence.py "$dir"
