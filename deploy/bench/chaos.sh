#!/usr/bin/env bash
# Issue 20's chaos soak: an LCERL run of the paper's shape (deploy/configs/lcerl.pbtxt, Hopper-v4) at a reduced
# budget with many workers, while a seeded schedule SIGKILLs workers (each replaced by a new one on the same
# "host") and SIGSTOPs others for longer than their lease before waking them. Lockstep: the run must end with the
# reference runner's curve.csv (all columns but wall_seconds), generations.jsonl and final_actor.pb byte for byte.
# Both modes: every elite transition applied exactly once (service.json). --hosts H > 1 spreads the workers over
# the root network namespace and H-1 namespaces of their own (veth pairs, made and deleted here; needs root), all
# roles through one Discovery Server, UDP only. The same run undisturbed first gives the wall-time cost.
#   deploy/bench/chaos.sh [--workers 16] [--seed 1] [--mode lockstep|async] [--hosts 1] [--budget 20000] [--out DIR]
# Prints the figures and writes OUT/chaos.json. Exit 0 when the run completed and matched; 1 otherwise.
set -uo pipefail
cd "$(dirname "$0")/../.."
workers=16 seed=1 mode=lockstep hosts=1 budget=20000 out=runs/chaos domain=61
while (($#)); do
  case $1 in
    --workers) workers=$2 ;; --seed) seed=$2 ;; --mode) mode=$2 ;; --hosts) hosts=$2 ;; --budget) budget=$2 ;;
    --out) out=$2 ;; --domain) domain=$2 ;;
    *) echo "chaos.sh: unknown flag $1" >&2; exit 2 ;;
  esac
  shift 2
done
[[ $mode == lockstep || $mode == async ]] || { echo "chaos.sh: --mode is lockstep or async" >&2; exit 2; }
bin=build/bin
lease=3
sets=(--set "budget.counted_steps=$budget" --set td3.start_steps=2000 --set eval.interval_steps=5000
      --set eval.episodes=2 --set lcerl.final_eval_episodes=2 --set checkpoint.interval_steps=0
      --set "service.mode=${mode^^}" --set "service.worker_lease_seconds=$lease"
      --set service.worker_idle_exit_seconds=30)
config=(--config deploy/configs/lcerl.pbtxt)
rm -rf "$out" && mkdir -p "$out"

# Namespaces: lcerl-chaos-<k>, 10.232.<k>.1 (root side) / .2 (inside).
namespaces=() server=""
cleanup() {
  for ns in "${namespaces[@]}"; do ip netns del "$ns" 2>/dev/null; done
  jobs -p | xargs -r kill -9 2>/dev/null
}
trap cleanup EXIT
if ((hosts > 1)); then
  [[ $(id -u) == 0 ]] || { echo "chaos.sh: --hosts needs root (ip netns)" >&2; exit 2; }
  for ((k = 1; k < hosts; ++k)); do
    ns=lcerl-chaos-$k
    ip netns add "$ns" && namespaces+=("$ns")
    ip link add "lcch${k}a" type veth peer name "lcch${k}b" && ip link set "lcch${k}b" netns "$ns"
    ip addr add "10.232.$k.1/24" dev "lcch${k}a" && ip link set "lcch${k}a" up
    ip netns exec "$ns" ip addr add "10.232.$k.2/24" dev "lcch${k}b"
    ip netns exec "$ns" ip link set "lcch${k}b" up && ip netns exec "$ns" ip link set lo up
  done
  # One server for all: it listens on every root-side address the namespaces reach it by (the first here;
  # each namespace routes to 10.232.0.0/16 through its own veth).
  for ((k = 1; k < hosts; ++k)); do ip netns exec "lcerl-chaos-$k" ip route add 10.232.0.0/16 dev "lcch${k}b" 2>/dev/null; done
  server=10.232.1.1:11911
  /usr/bin/fast-discovery-server -i 0 -l 10.232.1.1 -p 11911 >"$out/discovery.log" 2>&1 &
  sets+=(--set dds.shm_transport=false)
fi
role_args() {  # run_dir run_id
  local a=("${config[@]}" "${sets[@]}" --set "output_dir=$1" --set "run_id=$2" --domain "$domain" --log-level warn)
  [[ -n $server ]] && a+=(--discovery-server "$server")
  printf '%s\n' "${a[@]}"
}

declare -A worker_host=()  # pid -> host index
start_worker() {  # run_dir run_id host -> prints pid
  local args
  mapfile -t args < <(role_args "$1" "$2")
  if (($3 == 0)); then
    "$bin/lcerl-worker" "${args[@]}" >>"$1/logs/workers.log" 2>&1 &
  else
    ip netns exec "lcerl-chaos-$3" "$bin/lcerl-worker" "${args[@]}" >>"$1/logs/workers.log" 2>&1 &
  fi
  echo $!
}

# One service run; with chaos=1 under the schedule. Sets wall_s, kills, stops.
service_run() {  # run_dir chaos
  local dir=$1 chaos=$2 run_id="chaos-$seed-$$-$2" args pids=() start
  mkdir -p "$dir/logs"
  mapfile -t args < <(role_args "$dir" "$run_id")
  start=$(date +%s.%N)
  "$bin/lcerl-learner" "${args[@]}" >"$dir/logs/learner.log" 2>&1 &
  local learner=$!
  for ((i = 0; i < workers; ++i)); do
    local pid
    pid=$(start_worker "$dir" "$run_id" $((i % hosts)))
    pids+=("$pid") && worker_host[$pid]=$((i % hosts))
  done
  "$bin/lcerl-coordinator" "${args[@]}" >"$dir/logs/coordinator.log" 2>&1 &
  local coordinator=$! now
  declare -A wake=()  # stopped pid -> when to wake (s)
  kills=0 stops=0
  RANDOM=$seed
  sleep 5  # past discovery and the warm-up's first episodes
  while kill -0 "$coordinator" 2>/dev/null; do
    now=$(date +%s)
    for p in "${!wake[@]}"; do
      ((now >= wake[$p])) && kill -CONT "$p" 2>/dev/null && unset "wake[$p]"
    done
    if ((chaos)); then
      local idx=$((RANDOM % ${#pids[@]})) action=$((RANDOM % 3)) victim
      victim=${pids[$idx]}
      if ((action == 0)) && [[ -z ${wake[$victim]:-} ]]; then
        kill -9 "$victim" 2>/dev/null && ((++kills))
        local host=${worker_host[$victim]}
        pids[$idx]=$(start_worker "$dir" "$run_id" "$host")
        worker_host[${pids[$idx]}]=$host
      elif ((action == 1)) && [[ -z ${wake[$victim]:-} ]] && ((${#wake[@]} < workers / 4)); then
        kill -STOP "$victim" 2>/dev/null && ((++stops)) && wake[$victim]=$((now + lease + 2))
      fi
    fi
    sleep $((1 + RANDOM % 3))
  done
  for p in "${!wake[@]}"; do kill -CONT "$p" 2>/dev/null; done
  wait "$coordinator"
  local code=$?
  wall_s=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
  # The others end on the coordinator's STOP (a worker woken after it: worker_idle_exit_seconds).
  for p in "$learner" "${pids[@]}"; do
    for _ in $(seq 60); do kill -0 "$p" 2>/dev/null || break; sleep 1; done
    kill -9 "$p" 2>/dev/null
  done
  return $code
}

json() {  # run_dir field: its value in service.json, or null
  local v
  v=$(grep -o "\"$2\":[-0-9.]*" "$1/service.json" 2>/dev/null | head -1 | cut -d: -f2)
  echo "${v:-null}"
}
curve() { cut -d, -f1,2,4- "$1/curve.csv"; }  # without wall_seconds

echo "chaos.sh: $mode, $workers workers on $hosts host(s), budget $budget, seed $seed" >&2
if [[ $mode == lockstep ]]; then
  "$bin/lcerl" train --runner reference "${config[@]}" "${sets[@]}" --out "$out/reference" --log-level warn ||
    { echo "chaos.sh: the reference run failed" >&2; exit 1; }
fi
service_run "$out/undisturbed" 0 || { echo "chaos.sh: the undisturbed run failed ($out/undisturbed/logs)" >&2; exit 1; }
undisturbed_s=$wall_s
service_run "$out/chaos" 1
code=$?
chaos_s=$wall_s
ok=1
[[ $code == 0 ]] || { ok=0; echo "chaos.sh: the run under chaos failed, exit $code ($out/chaos/logs)" >&2; }
matched=null
if [[ $mode == lockstep && $code == 0 ]]; then
  matched=true
  cmp -s <(curve "$out/chaos") <(curve "$out/reference") || matched=false
  cmp -s "$out/chaos/generations.jsonl" "$out/reference/generations.jsonl" || matched=false
  cmp -s "$out/chaos/final_actor.pb" "$out/reference/final_actor.pb" || matched=false
  [[ $matched == true ]] || ok=0
fi
applied=$(json "$out/chaos" elite_transitions_applied) expected=$(json "$out/chaos" elite_transitions_expected)
[[ $applied != null && $applied == "$expected" ]] || ok=0
cat >"$out/chaos.json" <<EOF
{"mode":"$mode","workers":$workers,"hosts":$hosts,"budget":$budget,"seed":$seed,"kills":$kills,"stops":$stops,
"exit_code":$code,"matches_reference":$matched,"learner_counted_steps":$(json "$out/chaos" learner_counted_steps),
"elite_transitions_applied":$applied,"elite_transitions_expected":$expected,
"duplicates_dropped":$(json "$out/chaos" duplicates_dropped),"workers_lost":$(json "$out/chaos" workers_lost),
"tasks_reissued":$(json "$out/chaos" tasks_reissued),"assignments_lost":$(json "$out/chaos" assignments_lost),
"tasks_timed_out":$(json "$out/chaos" tasks_timed_out),"undisturbed_wall_s":$undisturbed_s,"chaos_wall_s":$chaos_s}
EOF
cat "$out/chaos.json"
((ok)) && echo "chaos.sh: passed" >&2 || echo "chaos.sh: FAILED" >&2
((ok))
