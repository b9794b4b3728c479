#!/usr/bin/env python3
"""The critic at the RL actor's collapses (issue 14): for every run under STUDY_DIR that kept metrics/*.csv, the
learner's critic loss and mean Q at the evaluations where the RL actor collapsed (its return below half of the
best evaluation before it, from --from counted steps on: the report's collapse rule), against the evaluations
where it did not. Both grow over a run and collapses come late, so each value is also taken relative to the
evaluation before it (5,000 counted steps earlier): a jump of the loss or of Q just before a collapse shows there.

  docs/results/critic_at_collapses.py docs/results/hopper300k [--from 60000]
"""
import argparse
import csv
import glob
import os
import statistics


def read_metrics(run_dir):
    by_step = {}
    for path in glob.glob(os.path.join(run_dir, "metrics", "*.csv")):
        with open(path) as f:
            for row in csv.DictReader(f):
                by_step.setdefault(int(row["step"]), {})[row["tag"]] = float(row["value"])
    return by_step


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("study")
    parser.add_argument("--from", dest="start", type=int, default=60000)
    args = parser.parse_args()
    arms = {}
    for run_dir in sorted(glob.glob(os.path.join(args.study, "*", "seed*"))):
        metrics = read_metrics(run_dir)
        evals = [s for s in sorted(metrics) if "eval/rl_return" in metrics[s]]
        if not any("learner/critic_loss" in metrics[s] for s in evals):
            continue
        arm = arms.setdefault(os.path.basename(os.path.dirname(run_dir)),
                              {"runs": 0, "collapse": [], "other": []})
        arm["runs"] += 1
        best, previous = float("-inf"), None
        for s in evals:
            m, r = metrics[s], metrics[s]["eval/rl_return"]
            if (s >= args.start and previous is not None and "learner/critic_loss" in m
                    and "learner/critic_loss" in metrics[previous] and metrics[previous]["learner/critic_loss"] > 0
                    and metrics[previous]["learner/mean_q"] > 0):
                kind = "collapse" if best > 0 and r < 0.5 * best else "other"
                arm[kind].append((m["learner/critic_loss"] / metrics[previous]["learner/critic_loss"],
                                  m["learner/mean_q"] / metrics[previous]["learner/mean_q"],
                                  m["learner/critic_loss"], m["learner/mean_q"]))
            best, previous = max(best, r), s
    print(f"From {args.start} counted steps on. Ratios: the value at an evaluation over the value at the one before "
          "(5,000 counted steps earlier), median over evaluations.\n")
    print("| arm | runs | collapse evals | other evals | critic loss ratio: collapse / other | "
          "mean Q ratio: collapse / other | critic loss (median): collapse / other | mean Q (median): collapse / other |")
    print("|---|---:|---:|---:|---|---|---|---|")
    for name, a in arms.items():
        def med(kind, i):
            return statistics.median(x[i] for x in a[kind]) if a[kind] else float("nan")
        print(f"| {name} | {a['runs']} | {len(a['collapse'])} | {len(a['other'])} | "
              f"{med('collapse', 0):.2f} / {med('other', 0):.2f} | {med('collapse', 1):.3f} / {med('other', 1):.3f} | "
              f"{med('collapse', 2):.1f} / {med('other', 2):.1f} | {med('collapse', 3):.1f} / {med('other', 3):.1f} |")


if __name__ == "__main__":
    main()
