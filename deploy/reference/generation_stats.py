#!/usr/bin/env python3
"""Summarises a reference run's generations.jsonl: how often each DOPM candidate won, how often the secondary
(1.5 sigma) round was needed, how often children beat f_before, per operator. Usage: generation_stats.py DIR...
Prints one JSON object per run directory."""
import json
import sys


def summarise(run_dir):
    winners, rounds, ops = {}, {1: 0, 2: 0}, {}
    generations = 0
    for line in open(f"{run_dir}/generations.jsonl"):
        g = json.loads(line)
        generations += 1
        for c in g["children"]:
            op = ops.setdefault(c["operator"], {"children": 0, "beat_f_before": 0, "best_in_population": 0})
            op["children"] += 1
            if c["fitness"] is not None and g["f_before"] is not None and c["fitness"] > g["f_before"]:
                op["beat_f_before"] += 1
            if "winner" in c:
                winners[c["winner"]] = winners.get(c["winner"], 0) + 1
                rounds[c["sigma_rounds"]] += 1
        best = max(g["children"], key=lambda c: c["fitness"] if c["fitness"] is not None else float("-inf"))
        ops[best["operator"]]["best_in_population"] += 1
    proximal = sum(rounds.values())
    return {
        "run": run_dir,
        "generations": generations,
        "operators": ops,
        "proximal_winners": winners,
        "opposite_direction_won_fraction": (winners.get("minus", 0) + winners.get("second_minus", 0)) / proximal
        if proximal else None,
        "second_round_fraction": rounds[2] / proximal if proximal else None,
        "second_round_won_fraction": (winners.get("second_plus", 0) + winners.get("second_minus", 0)) / proximal
        if proximal else None,
    }


if __name__ == "__main__":
    for d in sys.argv[1:]:
        print(json.dumps(summarise(d)))
