#!/usr/bin/env bash
# The test suite (the second of the README's two commands; .ci/run runs it): installs
# what is missing, builds, runs every test in the release build.
#   --long      also the long validations left out of the default run (below)
# Then every libFuzzer harness runs for 15 s (scripts/fuzz.sh; MAGCHAIN_FUZZ_SECONDS).
#   --sanitize  then rebuilds with AddressSanitizer + UndefinedBehaviorSanitizer and runs
#               the suite again, and runs the threaded pipeline under ThreadSanitizer
# CI runs it without options; the sanitizer passes do not fit CI's 20-minute budget and
# are run before a change is handed in (docs/testing.md gives the times).
# Left out of the default run (--long runs them): the drag on the held sphere centred in a
# lattice cell, torque and drag on a lattice site and a face centre (the drag at the
# tests' placement and on a site and the torque at the tests' placement, at dx = a/3 and
# a/2, and the torque at a cell centre stay in), the option of lattice beads with the
# linear rule (torque and drag at the tests' placement, and the squeeze force at a/3),
# and the squeeze force's 16 placements at dx = a/3 and a/4 (the same at dx = a/2 stays
# in). docs/testing.md lists them.
set -euo pipefail
cd "$(dirname "$0")/.."
long=0
sanitize=0
for arg in "$@"; do
  case "$arg" in
    --long) long=1 ;;
    --sanitize) sanitize=1 ;;
    *) echo "test.sh: unknown option '$arg' (known: --long, --sanitize)" >&2; exit 2 ;;
  esac
done
long_tests='^SphFlow\.(DragIsWithinThreePercentWithTheSphereCentred|TorqueAndDragHoldOnALatticeSite|LatticeBeadsWithTheLinearRule|ApproachingSpheresFollowTheExactSqueezeForceAtA(Third|Quarter)OfTheRadius|ApproachingLatticeBeads)'
exclude=()
[ "$long" = 1 ] || exclude=(-E "$long_tests")
bash scripts/setup.sh
# The program and the test programs only (target magchain_tests, tests/CMakeLists.txt): the
# benchmarks, about a quarter of a full build's compile time, are built by scripts/main.sh.
MAGCHAIN_BUILD_TARGET=magchain_tests bash scripts/build.sh build
# ctest runs two test programs at once on two cores; OpenMP threads that spin while
# waiting would then take turns with each other for nothing.
export OMP_WAIT_POLICY=PASSIVE
ctest --test-dir build --output-on-failure -j "$(nproc)" "${exclude[@]}"
echo "test.sh: release build and tests done at ${SECONDS} s"
# The libFuzzer harnesses (tests/fuzz), built with clang in build-fuzz, each run briefly
# from its seed corpus (MAGCHAIN_FUZZ_SECONDS each, default 15; 0 leaves them out): any
# crash, leak, hang or out-of-memory fails the suite. docs/testing.md, *Fuzzing*.
fuzz_seconds=${MAGCHAIN_FUZZ_SECONDS:-15}
if [ "$fuzz_seconds" != 0 ]; then
  bash scripts/fuzz.sh "$fuzz_seconds"
  echo "test.sh: fuzzing done at ${SECONDS} s"
fi
# The sanitizer builds: -O1 with line tables only (-g1) compiles in about half the time
# of -O2 -g (measured on the largest test file: 10 s against 19 s) and still gives
# file:line in the reports.
sanitizer_opt="-O1 -g1 -DNDEBUG"
if [ "$sanitize" = 1 ]; then
  echo "== again with AddressSanitizer + UndefinedBehaviorSanitizer =="
  MAGCHAIN_BUILD_TARGET=magchain_tests bash scripts/build.sh build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=$sanitizer_opt" \
    -DMAGCHAIN_SANITIZE=ON -DMAGCHAIN_BENCH=OFF
  # Left out here: SphFlow.* (the long flow validations, about 18 min of test time in the
  # release pass), StokesModel.SimulatedCriticalFrequencyIsNearEq27
  # (40 s under ASan), which checks a number (its search also runs in CliSweep.SingleBeadCount),
  # and the multiblob chain's convergence, a dense solve of 5778 unknowns (the same code
  # runs under ASan on smaller systems in the other RigidMultiblob tests).
  # tests/render/lsan.supp: leaks inside libOSMesa itself (not magchain's) are suppressed.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 LSAN_OPTIONS=suppressions="$PWD/tests/render/lsan.supp" UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j "$(nproc)" \
      -E "^SphFlow\.|^StokesModel\.SimulatedCriticalFrequencyIsNearEq27$|^RigidMultiblob\.AChainsTurningFriction"
  echo "test.sh: sanitizer pass done at ${SECONDS} s"

  echo "== the pipeline tests with ThreadSanitizer =="
  cmake -S . -B build-tsan -G "Unix Makefiles" -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=$sanitizer_opt" -DMAGCHAIN_TSAN=ON \
    -DMAGCHAIN_BENCH=OFF >/dev/null
  # Only what the pipeline tests need: the program (the CLI, render-run, resume and live
  # tests start it) and four test programs. `magchain live` (Live.*, LivePlayback.*): the
  # engine thread, the render loop, the HTTP threads and the clip writer.
  cmake --build build-tsan -j "$(nproc)" --target magchain magchain_pipeline_tests magchain_render_tests \
    magchain_cli_tests magchain_stream_tests
  # LP_NUM_THREADS=0: llvmpipe rasterizes on the calling (render) thread. Its own worker
  # threads synchronise through futexes inside libOSMesa, which ThreadSanitizer cannot
  # see (false reports of races on Mesa's mutexes); images are the same bits either way.
  # The SPH scenes of these tests use fluid.threads = 1: OpenMP's runtime is not
  # instrumented either.
  LP_NUM_THREADS=0 TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 \
    ctest --test-dir build-tsan --output-on-failure -j "$(nproc)" \
    -R "^(EngineSession|RenderWorker|FramePipeline|RenderRun|MovingChain|Overlay|StepCli|RunStream|Resume|Serve|Live|LivePlayback)\.|^Stream\.AStreamIsReadWhileItIsWritten$"
fi
echo "test.sh: all passes done in ${SECONDS} s"
