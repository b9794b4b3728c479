#!/usr/bin/env bash
# Issue #6's benchmark: the same LCERL config (deploy/configs/bench_service_hopper.pbtxt: Hopper-v4, 100,000 counted
# steps, EA from j = 20,000) run by the sequential reference runner, the service in lockstep mode and in async mode,
# one after the other on an otherwise idle host; then a shorter async run with 8 workers for the in-run transport
# figures. Prints one line per run: wall time, counted steps/s, updates/s, the learner's busy fraction, the final
# output return, and the transport figures from service.json. Each run holds /tmp/lcerl-build.lock so that no
# build shares the cores with it.
#   deploy/bench/service_modes.sh [OUT_ROOT]      (default runs/bench_service; about 40 minutes on 2 cores)
# Before each run it takes the TD3 benchmark of the run's thread count (OUT_ROOT/<run>.td3.txt): the summary's
# "vs_td3" is the run's update rate in the update phase over that figure (issue 6's target: at least 0.9).
set -euo pipefail
cd "$(dirname "$0")/../.."
out_root=${1:-runs/bench_service}
config=deploy/configs/bench_service_hopper.pbtxt
lcerl=build/bin/lcerl
mkdir -p "$out_root"

only=${ONLY:-}  # ONLY="async async_1thread": just these runs (the others' directories are kept)

run() {  # name, flags...
  local name=$1; shift
  if [ -n "$only" ] && [[ " $only " != *" $name "* ]]; then return; fi
  local out="$out_root/$name"
  rm -rf "$out"
  local start end threads=2
  [[ " $* " == *" td3.threads=1 "* ]] && threads=1
  start=$(date +%s.%N)
  (
    flock 9
    # The TD3 benchmark just before the run, on the same cores: this shared VM's speed drifts by tens of percent
    # within an hour, so the run's update rate is compared with this figure, not with one from another time.
    build/bin/lcerl-bench td3 --obs 11 --act 3 --threads "$threads" | tail -1 >"$out_root/$name.td3.txt"
    "$lcerl" train --config "$config" --out "$out" --domain 120 "$@" >"$out_root/$name.log" 2>&1
  ) 9>/tmp/lcerl-build.lock
  end=$(date +%s.%N)
  echo "$name $(echo "$end - $start" | bc)" >>"$out_root/wall.txt"  # including the wait for the lock
}

[ -n "$only" ] || : >"$out_root/wall.txt"
run reference --runner reference
run lockstep --mode lockstep
run async --mode async
# Async with SGD children and evaluations on the learner's side thread forced on (AUTO leaves it off with no CPU beyond the lanes).
run async_side --mode async --set service.side_thread=SIDE_THREAD_ON
run async8 --mode async --workers 8 --set budget.counted_steps=40000
# The 2-core split: the learner's TD3 on one thread (one core), one worker on the other.
run async_1thread --mode async --workers 1 --set td3.threads=1 --set service.side_thread=SIDE_THREAD_OFF
# The same split with the side thread: the TD3 lane keeps its core, the side thread shares the worker's.
run async_1thread_side --mode async --workers 1 --set td3.threads=1 --set service.side_thread=SIDE_THREAD_ON
"$(dirname "$0")/service_modes_summary.sh" "$out_root"
