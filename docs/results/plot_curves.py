#!/usr/bin/env python3
"""Writes an SVG learning-curve plot from curve.csv files (no dependencies beyond the standard library).

usage: plot_curves.py OUT.svg TITLE LABEL=PATH/curve.csv [LABEL=PATH/curve.csv ...]
Plots rl_return_mean against counted_steps for every file, plus the mean across files where steps match.
"""
import csv
import sys

W, H, L, R, T, B = 720, 420, 70, 150, 40, 50
COLORS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd"]


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return [(int(r["counted_steps"]), float(r["rl_return_mean"])) for r in rows]


def main():
    out, title, specs = sys.argv[1], sys.argv[2], sys.argv[3:]
    curves = [(s.split("=", 1)[0], read(s.split("=", 1)[1])) for s in specs]
    xmax = max(x for _, c in curves for x, _ in c)
    ymax = max(y for _, c in curves for _, y in c)
    ymax = (int(ymax / 500) + 1) * 500
    ymin = 0.0

    def px(x):
        return L + (W - L - R) * x / xmax

    def py(y):
        return T + (H - T - B) * (1 - (y - ymin) / (ymax - ymin))

    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
             f'<rect width="{W}" height="{H}" fill="white"/>',
             f'<text x="{W / 2 - R / 2}" y="22" text-anchor="middle" font-size="14">{title}</text>']
    for i in range(0, 7):
        y = ymin + (ymax - ymin) * i / 6
        parts.append(f'<line x1="{L}" x2="{W - R}" y1="{py(y):.1f}" y2="{py(y):.1f}" stroke="#ddd"/>')
        parts.append(f'<text x="{L - 6}" y="{py(y) + 4:.1f}" text-anchor="end">{y:.0f}</text>')
    for i in range(0, 7):
        x = xmax * i / 6
        parts.append(f'<text x="{px(x):.1f}" y="{H - B + 18}" text-anchor="middle">{x / 1000:.0f}k</text>')
    parts.append(f'<rect x="{L}" y="{T}" width="{W - L - R}" height="{H - T - B}" fill="none" stroke="#444"/>')
    parts.append(f'<text x="{(L + W - R) / 2}" y="{H - 10}" text-anchor="middle">counted env steps</text>')
    parts.append(f'<text x="16" y="{(T + H - B) / 2}" transform="rotate(-90 16 {(T + H - B) / 2})" '
                 'text-anchor="middle">evaluation return (10 episodes)</text>')
    series = list(curves)
    common = sorted(set.intersection(*[set(x for x, _ in c) for _, c in curves]))
    if len(curves) > 1:
        by = [dict(c) for _, c in curves]
        series.append(("mean", [(x, sum(d[x] for d in by) / len(by)) for x in common]))
    for i, (label, c) in enumerate(series):
        mean = label == "mean"
        color = "black" if mean else COLORS[i % len(COLORS)]
        points = " ".join(f"{px(x):.1f},{py(y):.1f}" for x, y in c)
        width = 2.5 if mean else 1.3
        parts.append(f'<polyline points="{points}" fill="none" stroke="{color}" stroke-width="{width}"/>')
        ly = T + 16 + 18 * i
        parts.append(f'<line x1="{W - R + 12}" x2="{W - R + 36}" y1="{ly}" y2="{ly}" stroke="{color}" stroke-width="{width}"/>')
        parts.append(f'<text x="{W - R + 42}" y="{ly + 4}">{label}</text>')
    parts.append("</svg>")
    with open(out, "w") as f:
        f.write("\n".join(parts) + "\n")


if __name__ == "__main__":
    main()
