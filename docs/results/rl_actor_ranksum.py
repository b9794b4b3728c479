#!/usr/bin/env python3
"""The RL actor's final return (the last curve row's rl_return_mean, not the output actor's) of every LCERL arm
against the TD3 arms: exact two-sided Wilcoxon rank-sum (Mann-Whitney U) over seeds, the study's secondary
measure (the report tests the output actor). Finished runs only; exact enumeration, so no ties allowed.

  docs/results/rl_actor_ranksum.py docs/results/hopper300k --arms lcerl,lcerl_1M --against td3_50k,td3_1M
"""
import argparse
import csv
import glob
import itertools
import os


def finals(study, arm):
    out = []
    for run in sorted(glob.glob(os.path.join(study, arm, "seed*"))):
        config = open(os.path.join(run, "config.pbtxt")).read()
        budget = int(config.split("counted_steps:")[1].split()[0])
        rows = list(csv.DictReader(open(os.path.join(run, "curve.csv"))))
        if int(rows[-1]["counted_steps"]) >= budget:
            out.append(float(rows[-1]["rl_return_mean"]))
    return out


def exact_p(a, b):
    pooled = sorted(a + b)
    assert len(set(pooled)) == len(pooled), "ties: use a normal approximation"
    rank = {v: i + 1 for i, v in enumerate(pooled)}
    n, mean = len(a), len(a) * len(b) / 2
    u = sum(rank[v] for v in a) - n * (n + 1) / 2
    us = [sum(c) - n * (n + 1) / 2 for c in itertools.combinations(range(1, len(pooled) + 1), n)]
    return u, sum(abs(x - mean) >= abs(u - mean) - 1e-9 for x in us) / len(us)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("study")
    parser.add_argument("--arms", required=True)
    parser.add_argument("--against", required=True)
    args = parser.parse_args()
    against = {name: finals(args.study, name) for name in args.against.split(",")}
    print("| arm | RL actor finals | " + " | ".join(f"vs {b}: U, p" for b in against) + " |")
    print("|---|---|" + "---|" * len(against))
    for arm in args.arms.split(","):
        a = finals(args.study, arm)
        cells = []
        for b in against.values():
            u, p = exact_p(a, b)
            cells.append(f"{u:g} of {len(a) * len(b)}, {p:.3f}")
        print(f"| {arm} | {' / '.join(f'{x:.1f}' for x in a)} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
