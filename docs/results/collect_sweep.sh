#!/usr/bin/env bash
# Copies a sweep's small files into the work tree for committing (docs/experiments.md): the plan, and for every
# finished run config.pbtxt, curve.csv, output.json (LCERL), launches.jsonl and metrics/*.csv; never checkpoints
# or buffers.
# Then the report over every finished run in DEST, without the per-run fitness charts.
#   docs/results/collect_sweep.sh /work/sweeps/hopper300k docs/results/hopper300k [BASELINE]
# DEST may already hold a larger plan (a study continued in a second sweep directory, say after its first one was
# lost with its machine): then every arm of SWEEP's plan must be one of DEST's arms with the same config, DEST's
# plan is kept, and SWEEP's runs join DEST's.
set -euo pipefail
sweep=$1 dest=$2 baseline=${3:-}
lcerl="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/build/bin/lcerl"
mkdir -p "$dest"
if [[ -f $dest/sweep.pbtxt ]] && ! cmp -s "$sweep/sweep.pbtxt" "$dest/sweep.pbtxt"; then
  python3 - "$sweep/sweep.pbtxt" "$dest/sweep.pbtxt" <<'PY'
import re, sys
def arms(path):
    text = open(path).read()
    return dict(re.findall(r'arm \{\n  name: "([^"]+)"\n  config_text: "((?:[^"\\]|\\.)*)"', text))
source, dest = arms(sys.argv[1]), arms(sys.argv[2])
for name, config in source.items():
    if name not in dest:
        sys.exit(f"{sys.argv[1]}: arm {name} is not in {sys.argv[2]}'s plan")
    if dest[name] != config:
        sys.exit(f"{sys.argv[1]}: arm {name} has another config than in {sys.argv[2]}'s plan")
PY
  echo "joining $sweep's runs to the plan in $dest/sweep.pbtxt" >&2
else
  cp "$sweep/sweep.pbtxt" "$dest/"
fi
for run in "$sweep"/*/seed*/; do
  run=${run%/}
  [[ -f $run/final_actor.pb ]] || continue
  rel=${run#"$sweep"/}
  mkdir -p "$dest/$rel"
  for f in config.pbtxt curve.csv output.json launches.jsonl; do
    [[ -f $run/$f ]] && cp "$run/$f" "$dest/$rel/"
  done
  # The learner's scalars beside each evaluation (critic loss, mean Q, ...): tens of KB, for reading collapses.
  for f in "$run"/metrics/*.csv; do
    [[ -f $f ]] && mkdir -p "$dest/$rel/metrics" && cp "$f" "$dest/$rel/metrics/"
  done
done
rm -f "$dest"/report/fitness_*.svg  # of reports made before --no-fitness-charts
"$lcerl" report "$dest" --out "$dest/report" --no-fitness-charts ${baseline:+--baseline "$baseline"} > /dev/null
echo "collected $(ls -d "$dest"/*/seed* 2>/dev/null | wc -l) finished runs into $dest" >&2
