#!/usr/bin/env bash
# The default build (MAGCHAIN_NATIVE=OFF) runs on any x86-64 machine: outside the
# functions Highway compiles per target (namespaces N_SSE4, N_AVX2, N_AVX3, which run
# only where the CPU has them, docs/simd.md), the program holds no instruction beyond the
# x86-64 baseline (SSE2): no VEX/EVEX-encoded instruction (AVX, AVX2, FMA, AVX-512), no
# AVX-512 mask instruction, no BMI, POPCNT, SSSE3 or SSE4 one.
# Usage: baseline_isa.sh MAGCHAIN_BINARY
set -euo pipefail
bin=$1
bad=$(objdump -d --no-show-raw-insn -C "$bin" | awk '
  /^[0-9a-f]+ <.*>:$/ { fn = $0; next }
  /^ +[0-9a-f]+:\t(v[a-z0-9]+|kmov[a-z]*|kand[a-z]*|kor[a-z]*|andn|shlx|shrx|sarx|bzhi|pdep|pext|tzcnt|lzcnt|popcnt|pshufb|palignr|pmulld|ptest|pminsd|pmaxsd|pblendw|blendvpd|blendvps|roundsd|roundpd|dppd|crc32) / {
    if (fn !~ /N_(SSE4|AVX2|AVX3)::/ && !(fn in seen)) { seen[fn] = 1; print fn }
  }')
if [ -n "$bad" ]; then
  echo "FAIL: instructions beyond x86-64 (SSE2) outside the per-target functions, in:" >&2
  echo "$bad" | head -20 >&2
  exit 1
fi
n=$(objdump -d --no-show-raw-insn -C "$bin" | grep -c '^[0-9a-f]* <.*N_AVX[23]::' || true)
echo "baseline x86-64 outside the per-target functions; $n AVX2/AVX-512 functions inside them"
