#!/usr/bin/env python3
"""What the shared replay buffer D holds, from a run's generations.jsonl (docs/lcerl.md): at every multiple of
--every counted steps, the share of D's transitions that came from elite episodes (the rest are the RL actor's own,
exploratory ones). Paper-literal counting stores exactly the counted steps, in order: the RL actor's episodes
between generations and each generation's elite episodes (counted_steps .. counted_steps_end), so the contents of
a FIFO buffer of capacity C are the last C of that sequence.

  docs/results/buffer_composition.py RUN_DIR [--every 25000] [--csv]
"""
import argparse
import json
import os
import re


def capacity_of(run_dir):
    text = open(os.path.join(run_dir, "config.pbtxt")).read()
    td3 = re.search(r"td3 \{(.*?)\n\}", text, re.S).group(1)
    capacity = int(re.search(r"replay_capacity: (\d+)", td3).group(1))
    budget = int(re.search(r"counted_steps: (\d+)", text).group(1))
    return min(capacity, budget)


def segments(run_dir):
    """(kind, start, end) of stored transitions in counted-step order: kind 'rl' or 'elite'."""
    out, last_end = [], 0
    with open(os.path.join(run_dir, "generations.jsonl")) as f:
        for line in f:
            g = json.loads(line)
            if g["counted_steps"] > last_end:
                out.append(("rl", last_end, g["counted_steps"]))
            out.append(("elite", g["counted_steps"], g["counted_steps_end"]))
            last_end = g["counted_steps_end"]
    return out, last_end


def elite_share(segs, j, capacity):
    lo = max(0, j - capacity)
    elite = total = 0
    for kind, a, b in segs:
        a, b = max(a, lo), min(b, j)
        if b > a:
            total += b - a
            elite += (b - a) if kind == "elite" else 0
    rl_tail = max(0, j - max(lo, segs[-1][2] if segs else 0)) if segs else j - lo
    total += rl_tail  # RL steps after the last generation recorded
    return elite / total if total else 0.0, total


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run_dir")
    p.add_argument("--every", type=int, default=25000)
    p.add_argument("--csv", action="store_true")
    a = p.parse_args()
    capacity = capacity_of(a.run_dir)
    segs, end = segments(a.run_dir)
    budget = int(re.search(r"counted_steps: (\d+)", open(os.path.join(a.run_dir, "config.pbtxt")).read()).group(1))
    print("counted_steps,buffer_size,elite_share" if a.csv else f"{a.run_dir}: D capacity {capacity}")
    for j in range(a.every, budget + 1, a.every):
        share, size = elite_share(segs, j, capacity)
        print(f"{j},{size},{share:.4f}" if a.csv else f"  j = {j:>7}: D holds {size:>7} transitions, {100 * share:5.1f} % from elites")


if __name__ == "__main__":
    main()
