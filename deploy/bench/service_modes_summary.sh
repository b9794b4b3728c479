#!/usr/bin/env bash
# The table of deploy/bench/service_modes.sh from its run directories: one line per run.
#   deploy/bench/service_modes_summary.sh [OUT_ROOT]
set -euo pipefail
out_root=${1:-runs/bench_service}
num() { grep -o "\"$2\":[^,}]*" "$1" 2>/dev/null | head -1 | cut -d: -f2 || true; }
# busy%: time in TD3 updates / the run's time; phase%: the same over the update phase (from the warm-up's end, when
# the service's learner reports it); upd/s_ph: updates per second of that phase.
# td3: the TD3 benchmark taken just before the run (updates/s); vs_td3 = upd/s_ph / td3.
printf '%-18s %8s %8s %8s %9s %8s %6s %6s %9s %7s %6s %8s %s\n' run wall_s counted updates upd_per_s steps/s busy% phase% upd/s_ph td3 vs_td3 output transport
for dir in "$out_root"/*/; do
  name=$(basename "$dir")
  [ -f "$dir/output.json" ] || { echo "$name: no output.json (see $out_root/$name.log)"; continue; }
  o="$dir/output.json"
  wall=$(num "$o" wall_seconds)  # the run itself (wall.txt also holds the wait for the build lock)
  counted=$(num "$o" counted_steps); updates=$(num "$o" updates); busy_s=$(num "$o" update_seconds)
  run_s=$(num "$o" wall_seconds)
  transport=""
  phase_s=0
  if [ -f "$dir/service.json" ]; then
    s="$dir/service.json"
    phase_s=$(num "$s" learner_update_phase_seconds); phase_s=${phase_s:-0}
    transport="transitions p50/p99 $(num "$s" transition_latency_p50_ms)/$(num "$s" transition_latency_p99_ms) ms"
    transport+=" ($(num "$s" transitions_received) in $(num "$s" transition_batches) batches);"
    transport+=" tasks p50/p99 per worker:"
    transport+=$(grep -o '"task_latency_p50_ms":[^,]*,"task_latency_p99_ms":[^,]*' "$s" |
                 sed 's/"task_latency_p50_ms":/ /; s/,"task_latency_p99_ms":/\//' | tr -d '\n')
  fi
  td3=$(grep -o '[0-9.]* updates/s' "$out_root/$name.td3.txt" 2>/dev/null | cut -d' ' -f1 || true)
  awk -v n="$name" -v w="$wall" -v c="$counted" -v u="$updates" -v b="$busy_s" -v r="$run_s" -v p="$phase_s" \
      -v out="$(num "$o" rl_return_mean)" -v t="$transport" -v td3="${td3:-0}" \
    'BEGIN { ph = p > 0 ? sprintf("%6.1f", 100 * b / p) : "     -"; rate = p > 0 ? sprintf("%9.1f", u / p) : "        -";
             bench = td3 > 0 ? sprintf("%7.1f", td3) : "      -";
             vs = (td3 > 0 && p > 0) ? sprintf("%6.2f", u / p / td3) : "     -";
             printf "%-18s %8.1f %8d %8d %9.1f %8.1f %6.1f %s %s %s %s %8.1f %s\n", n, w, c, u, u / r, c / r, 100 * b / r, ph, rate, bench, vs, out, t }'
done
