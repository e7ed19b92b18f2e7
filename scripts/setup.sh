#!/usr/bin/env bash
# Installs every Debian package magchain needs to build, test and run.
# Idempotent; run as root on Debian 12. Nothing is downloaded at build time.
#   scripts/setup.sh           build, test and run
#   scripts/setup.sh --bench   also what the benchmarks compare against (PySPH)
set -euo pipefail

packages=(
  g++ cmake make pkg-config git
  libeigen3-dev            # engine linear algebra
  libcli11-dev             # command-line parsing
  libtomlplusplus-dev      # scenario files (TOML)
  nlohmann-json3-dev       # summary.json and step replies
  libfmt-dev               # formatting of messages
  libgtest-dev libgmock-dev  # tests
  libbenchmark-dev         # benchmarks
  libosmesa6-dev libpng-dev libzstd-dev libimgui-dev  # renderer, frames, state stream
  fonts-dejavu-core        # the text of theory/sweep --plot charts
  libcpp-httplib-dev       # magchain serve and live: HTTP
  libturbojpeg0-dev        # magchain live: JPEG frames for the browser
  chromium chromium-driver python3-selenium  # the browser test of magchain live (tests/browser)
  zlib1g-dev zstd          # state stream: CRC-32 of its index; the zstd tool reads streams
  ffmpeg                   # run --movie / render.movie: MP4 from the frames (optional at run time)
  libopenmpi-dev openmpi-bin  # sweep over MPI ranks (CMake option MAGCHAIN_MPI), mpirun for its tests
  libhwy-dev               # SPH pair passes: Google Highway SIMD with run-time dispatch
  dpkg-dev                 # cpack -G DEB: dpkg-shlibdeps for the package's dependencies
  clang-14 libfuzzer-14-dev libclang-rt-14-dev libomp-14-dev  # scripts/fuzz.sh: libFuzzer harnesses (tests/fuzz)
)
if [ "${1:-}" = "--bench" ]; then
  packages+=(python3-pysph)  # bench_sph_throughput runs the same case in PySPH
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "setup: missing packages: ${missing[*]}; run this script as root (it uses apt-get)" >&2
  exit 1
fi

echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
