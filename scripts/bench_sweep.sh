#!/usr/bin/env bash
# Benchmark of the distributed sweep (docs/sweeps.md): wall time of the stokes Fig. 5 sweep
# (N = 4..11) and of a small sph sweep on 1 and 2 MPI ranks (one trial at a time per rank),
# with the parallel efficiency T1 / (2 T2); then the trial-runs and rounds a Fig. 5 sweep
# takes with bisection (--points 1) against the k-section at K = 4 and 8 points per round.
# Usage: scripts/bench_sweep.sh [BUILD_DIR]   (prints figures; asserts nothing)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
bin=$build/app/magchain
mpirun=(mpirun --allow-run-as-root --oversubscribe)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The sph sweep of tests/cli/test_sweep_distributed.cpp (3.6 k particles, N = 3).
cp tests/cli/sph_tiny_sweep.toml "$work/sph_small.toml"

seconds() { /usr/bin/time -f %e "$@" 2>&1 >/dev/null | tail -1; }

echo "machine: $(nproc) cores, $(date -u +%FT%TZ)"
stokes=(fig5_sweep --n 4..11 --points 2 --threads 1)
sph=("$work/sph_small.toml" --n 3 --points 2 --lo 0.7 --hi 1.4 --tol 0.5 --rotations 0.5 --threads 1)
for name in stokes sph; do
  declare -n args=$name
  t1=$(seconds "${mpirun[@]}" -np 1 "$bin" sweep "${args[@]}" --csv)
  t2=$(seconds "${mpirun[@]}" -np 2 "$bin" sweep "${args[@]}" --csv)
  eff=$(awk -v a="$t1" -v b="$t2" 'BEGIN { printf "%.2f", a / (2 * b) }')
  echo "$name sweep (${args[*]}): 1 rank $t1 s, 2 ranks $t2 s, efficiency $eff"
done

echo "trial-runs of the stokes Fig. 5 sweep (N = 4..11, tol 0.01, 4 rotations):"
echo "points  trials  rounds(sum over N)  rounds(longest N)"
for k in 1 4 8; do
  rm -rf "$work/k$k"
  "$bin" sweep fig5_sweep --n 4..11 --points "$k" --out "$work/k$k" --csv >/dev/null 2>&1
  awk -F, -v k="$k" 'NR > 1 { t += $6; r += $7; if ($7 > m) m = $7 }
    END { printf "%6d  %6d  %18d  %17d\n", k, t, r, m }' "$work/k$k/table.csv"
done
