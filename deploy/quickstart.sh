#!/usr/bin/env bash
# Set-up (deploy/setup.sh), then the main job: a short LCERL run on Hopper-v4 (deploy/configs/quickstart.pbtxt)
# through the distributed service on this host (coordinator, learner, 2 workers as processes over DDS), about
# 5 minutes on a 2-core machine. Prints the learning curve at the end and writes a report (report.md and SVG
# charts: learning curve, fitness per generation) into runs/quickstart/report/; everything is in runs/quickstart/.
#   deploy/quickstart.sh [extra lcerl train flags, e.g. --set seed=3 --out runs/mine]
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$repo/deploy/setup.sh"
build="${LCERL_BUILD_DIR:-$repo/build}"
cd "$repo"
out=runs/quickstart
for ((i = 1; i <= $#; i++)); do
  if [[ "${!i}" == "--out" ]]; then j=$((i + 1)); out="${!j}"; fi
done
# --overwrite: the quickstart starts its run afresh each time (lcerl train refuses to overwrite a run otherwise).
"$build/bin/lcerl" train --config deploy/configs/quickstart.pbtxt --out "$out" --overwrite "$@"
echo
echo "Learning curve ($out/curve.csv): counted steps, total env steps, RL actor and best archive actor returns"
column -s, -t < "$out/curve.csv" 2>/dev/null || cat "$out/curve.csv"
echo
echo "Per-generation records: $out/generations.jsonl; final actor: $out/final_actor.pb"
echo
"$build/bin/lcerl" report "$out" --out "$out/report" > /dev/null
echo "Report: $out/report/report.md (final return, learning curve and fitness-per-generation SVGs):"
ls "$out/report"/*.svg | sed 's/^/  /'
# The run measured its output actor on the evaluation env seeded seed + eval.seed_offset, over
# lcerl.final_eval_episodes episodes (output.json); the same flags give the same episodes again.
seed=$(sed -n 's/^seed: //p' "$out/config.pbtxt")
offset=$(sed -n 's/^ *seed_offset: //p' "$out/config.pbtxt")
episodes=$(sed -n 's/^ *final_eval_episodes: //p' "$out/config.pbtxt")
echo "Evaluate the final actor again (output.json's episodes; --record-states FILE.csv keeps every step):"
echo "  $build/bin/lcerl eval --actor $out/final_actor.pb --config $out/config.pbtxt --episodes ${episodes:-10}" \
  "--seed $((${seed:-0} + ${offset:-100}))"
