#!/usr/bin/env python3
"""MEMG-v0 test-split summary (docs/results.md "## MEMG-v0"): Table VI form (cost k$, carbon t, mean +- std over
seeds) from the memg_test.json files `lcerl eval --split test --out DIR` writes, and a Fig. 12-form SVG of the mean
cumulative cost per algorithm from the memg_test_days.csv files.

  docs/results/memg/memg_summary.py runs/memg --svg docs/results/memg/memg_test_cost.svg
Expects RUNS/<algo>-s<seed>/ and RUNS/rule/ directories.
"""
import argparse
import csv
import json
import math
import pathlib
import re


def mean_std(values):
    m = sum(values) / len(values)
    return m, math.sqrt(sum((v - m) ** 2 for v in values) / len(values))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs")
    ap.add_argument("--svg")
    args = ap.parse_args()
    root = pathlib.Path(args.runs)
    groups = {}  # algo -> list of (seed, json, days csv rows)
    for d in sorted(root.iterdir()):
        m = re.fullmatch(r"(td3|ddpg|lcerl)-s(\d+)", d.name)
        name = "rule-based" if d.name == "rule" else (m.group(1).upper() if m else None)
        if name is None or not (d / "memg_test.json").exists():
            continue
        result = json.loads((d / "memg_test.json").read_text())
        with open(d / "memg_test_days.csv") as f:
            days = list(csv.DictReader(f))
        groups.setdefault(name, []).append((d.name, result, days))

    order = [n for n in ("DDPG", "TD3", "LCERL", "rule-based") if n in groups]
    print("| Algorithm | Seeds | Cost (thous. $) | Carbon (t) | Unmet energy (MWh) |")
    print("|---|---|---|---|---|")
    for name in order:
        runs = groups[name]
        cost = mean_std([r["cost_kusd"] for _, r, _ in runs])
        carbon = mean_std([r["carbon_t"] for _, r, _ in runs])
        unmet = mean_std([r["unmet_energy_kwh"] / 1000 for _, r, _ in runs])
        fmt = (lambda ms: f"{ms[0]:.2f} +- {ms[1]:.2f}") if len(runs) > 1 else (lambda ms: f"{ms[0]:.2f}")
        seeds = str(len(runs)) if name != "rule-based" else "deterministic"
        print(f"| {name} | {seeds} | {fmt(cost)} | {fmt(carbon)} | {fmt(unmet)} |")

    if not args.svg:
        return
    colours = {"DDPG": "#1f77b4", "TD3": "#ff7f0e", "LCERL": "#d62728", "rule-based": "#555555"}
    curves = {}
    for name in order:
        per_seed = [[float(row["cumulative_cost_kusd"]) for row in days] for _, _, days in groups[name]]
        n = min(len(c) for c in per_seed)
        curves[name] = [sum(c[i] for c in per_seed) / len(per_seed) for i in range(n)]
    days = max(len(c) for c in curves.values())
    top = max(c[-1] for c in curves.values())
    step = 10 ** math.floor(math.log10(top / 6))
    step *= 1 if top / step <= 6 else 2 if top / step <= 12 else 5
    ymax = math.ceil(top / step) * step
    W, H, L, R, T, B = 720, 440, 70, 20, 30, 50
    x = lambda d: L + (W - L - R) * d / days
    y = lambda v: H - B - (H - T - B) * v / ymax
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" '
           f'font-size="12">', '<rect width="100%" height="100%" fill="white"/>',
           f'<text x="{W / 2}" y="18" text-anchor="middle" font-size="14">MEMG-v0 test split: cumulative cost '
           f'(mean over seeds)</text>']
    v = 0
    while v <= ymax + 1e-9:
        out.append(f'<line x1="{L}" x2="{W - R}" y1="{y(v):.1f}" y2="{y(v):.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{L - 6}" y="{y(v) + 4:.1f}" text-anchor="end">{v:g}</text>')
        v += step
    for d in range(0, days + 1, 25):
        out.append(f'<text x="{x(d):.1f}" y="{H - B + 16}" text-anchor="middle">{d}</text>')
    out.append(f'<line x1="{L}" x2="{W - R}" y1="{H - B}" y2="{H - B}" stroke="black"/>')
    out.append(f'<line x1="{L}" x2="{L}" y1="{T}" y2="{H - B}" stroke="black"/>')
    out.append(f'<text x="{(L + W - R) / 2}" y="{H - 12}" text-anchor="middle">test day</text>')
    out.append(f'<text transform="translate(18,{(T + H - B) / 2}) rotate(-90)" text-anchor="middle">'
               f'cumulative cost (thousand $)</text>')
    for k, (name, c) in enumerate(curves.items()):
        pts = " ".join(f"{x(i):.1f},{y(v):.1f}" for i, v in enumerate([0.0] + c))
        out.append(f'<polyline fill="none" stroke="{colours[name]}" stroke-width="2" points="{pts}"/>')
        ly = T + 10 + 18 * k
        out.append(f'<line x1="{L + 12}" x2="{L + 36}" y1="{ly}" y2="{ly}" stroke="{colours[name]}" '
                   f'stroke-width="2"/>')
        out.append(f'<text x="{L + 42}" y="{ly + 4}">{name} ({c[-1]:.2f} k$)</text>')
    out.append("</svg>")
    pathlib.Path(args.svg).write_text("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
