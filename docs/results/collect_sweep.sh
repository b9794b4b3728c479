#!/usr/bin/env bash
# Copies a sweep's small files into the work tree for committing (docs/experiments.md): the plan, and for every
# finished run config.pbtxt, curve.csv, output.json (LCERL) and launches.jsonl; never checkpoints or buffers.
# Then the sweep's report over the finished runs, without the per-run fitness charts.
#   docs/results/collect_sweep.sh /work/sweeps/hopper300k docs/results/hopper300k [BASELINE]
set -euo pipefail
sweep=$1 dest=$2 baseline=${3:-}
lcerl="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/build/bin/lcerl"
mkdir -p "$dest"
cp "$sweep/sweep.pbtxt" "$dest/"
for run in "$sweep"/*/seed*/; do
  run=${run%/}
  [[ -f $run/final_actor.pb ]] || continue
  rel=${run#"$sweep"/}
  mkdir -p "$dest/$rel"
  for f in config.pbtxt curve.csv output.json launches.jsonl; do
    [[ -f $run/$f ]] && cp "$run/$f" "$dest/$rel/"
  done
done
"$lcerl" report "$sweep" --out "$dest/report" ${baseline:+--baseline "$baseline"} > /dev/null
rm -f "$dest"/report/fitness_*.svg
sed -i '/^## Fitness per generation/,$d' "$dest/report/report.md"
echo "collected $(ls -d "$dest"/*/seed* 2>/dev/null | wc -l) finished runs into $dest" >&2
