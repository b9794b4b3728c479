#!/usr/bin/env bash
# Set-up (deploy/setup.sh), then the main job: a short LCERL run on Hopper-v4 (deploy/configs/quickstart.pbtxt)
# through the distributed service on this host (coordinator, learner, 2 workers as processes over DDS), about
# 5 minutes on a 2-core machine. Prints the learning curve at the end; everything is in runs/quickstart/.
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
"$build/bin/lcerl" train --config deploy/configs/quickstart.pbtxt --out "$out" "$@"
echo
echo "Learning curve ($out/curve.csv): counted steps, total env steps, RL actor and best archive actor returns"
column -s, -t < "$out/curve.csv" 2>/dev/null || cat "$out/curve.csv"
echo
echo "Per-generation records: $out/generations.jsonl; final actor: $out/final_actor.pb"
echo "Evaluate it again: $build/bin/lcerl eval --actor $out/final_actor.pb --task Hopper-v4 --episodes 10"
