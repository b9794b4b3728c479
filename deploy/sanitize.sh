#!/usr/bin/env bash
# The unit tests under sanitizers (run by .ci/run after the test suite): every single-process test binary under
# AddressSanitizer + UndefinedBehaviorSanitizer, and the threaded units (TD3's two-lane executor, the learner's
# side thread, the service metrics queue) under ThreadSanitizer. Separate build trees beside build/:
#   deploy/sanitize.sh                 both
#   deploy/sanitize.sh address         ASan + UBSan only
#   deploy/sanitize.sh thread          TSan only
# A sanitizer report fails the test that triggered it (halt_on_error), and so this script.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
which=${1:-all}
jobs=$(nproc)

# configure_and_build DIR SANITIZERS TARGET...
configure_and_build() {
  local dir=$1 sanitizers=$2
  shift 2
  cmake -S "$repo" -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLCERL_SANITIZE="$sanitizers" > /dev/null
  cmake --build "$dir" -j "$jobs" --target "$@"
}

# run_test DIR BINARY [GTEST_FILTER]
run_test() {
  local dir=$1 binary=$2 filter=${3:-*}
  echo "sanitize: $binary ($filter)" >&2
  "$dir/bin/tests/$binary" --gtest_filter="$filter" --gtest_brief=1
}

if [[ $which == all || $which == address ]]; then
  dir="${LCERL_ASAN_BUILD_DIR:-$repo/build-asan}"
  units=(util_test rng_test config_test validate_test io_test cli_test nn_test learner_test rollout_worker_test
         coordinator_test erl_test reference_test run_metrics_test env_test memg_test)
  configure_and_build "$dir" address,undefined "${units[@]}" security_test
  export ASAN_OPTIONS=abort_on_error=1:detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
  for unit in "${units[@]}"; do
    # SAC's 10,000-step Hopper run takes 7 minutes under ASan (24 s without); its code runs in the shorter tests.
    if [[ $unit == learner_test ]]; then
      run_test "$dir" "$unit" '*-EmbeddedTrainerTest.SacOnHopperEndsFarAboveARandomPolicy'
    else
      run_test "$dir" "$unit"
    fi
  done
  # The DDS Security files (OpenSSL: keys, certificates, S/MIME) without participants; the access tests stay out:
  # Fast DDS 2.9 itself deletes a writer that access control refused with a mismatched operator delete.
  run_test "$dir" security_test 'SecuritySetup.*:SecurityChecks.*'
fi

if [[ $which == all || $which == thread ]]; then
  dir="${LCERL_TSAN_BUILD_DIR:-$repo/build-tsan}"
  configure_and_build "$dir" thread learner_test run_metrics_test
  export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1
  run_test "$dir" learner_test 'Td3Test.*:EmbeddedTrainerTest.SameSeed*:SideThread.*'
  run_test "$dir" run_metrics_test
fi
echo "sanitize: clean" >&2
