#!/usr/bin/env bash
# Set-up (deploy/setup.sh), then the main job: a short LCERL run on Hopper-v4 (deploy/configs/quickstart.pbtxt)
# through the distributed service on this host (coordinator, learner, 2 workers as processes over DDS), about
# 5 minutes on a 2-core machine. Prints the learning curve at the end and writes a report (report.md and SVG
# charts: learning curve, fitness per generation) into runs/quickstart/report/, and renders the final actor as
# runs/quickstart/final_actor.mp4; everything is in runs/quickstart/.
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
echo "Learning curve ($out/curve.csv, which keeps every digit): mean ± std return over the evaluation episodes"
# Rounded for reading; columns found by name, so a curve.csv with more of them still prints.
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i
                   printf "%13s %15s %9s %22s %22s\n", "counted steps", "total env steps", "wall (s)", "RL actor",
                          "best archive actor"
                   next }
         { archive = "-"
           if ($col["best_archive_return_mean"] != "")
             archive = sprintf("%.1f ± %.1f", $col["best_archive_return_mean"], $col["best_archive_return_std"])
           printf "%13d %15d %9.1f %22s %22s\n", $col["counted_steps"], $col["total_env_steps"],
                  $col["wall_seconds"], sprintf("%.1f ± %.1f", $col["rl_return_mean"], $col["rl_return_std"]),
                  archive }' "$out/curve.csv"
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
# A video of the final actor's first evaluation episode (offscreen MuJoCo, H.264; docs/render.md).
echo
"$build/bin/lcerl" render --actor "$out/final_actor.pb" --config "$out/config.pbtxt" \
  --seed $((${seed:-0} + ${offset:-100})) --out "$out/final_actor.mp4" > /dev/null
echo "Video of the final actor's first evaluation episode: $out/final_actor.mp4"
