#!/usr/bin/env python3
"""Resident memory over a long scan (bench/long_scan --csv) as an SVG line
chart: one line per CSV (label=path arguments), RSS in MiB against minutes
of the scan at 30 frames/s. Standard library only.
  plot_long_scan.py OUT.svg LABEL=run.csv [LABEL=run2.csv ...]"""
import csv
import sys

W, H, L, B, T, R = 640, 360, 60, 40, 30, 20  # size and margins
COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"]


def main():
    out, series = sys.argv[1], []
    for arg in sys.argv[2:]:
        label, path = arg.split("=", 1)
        with open(path) as f:
            rows = list(csv.DictReader(f))
        series.append((label, [(int(r["frames"]) / 1800.0, float(r["rss_mib"])) for r in rows]))
    xmax = max(x for _, pts in series for x, _ in pts)
    ymax = max(y for _, pts in series for _, y in pts) * 1.15
    sx = lambda x: L + (W - L - R) * x / xmax
    sy = lambda y: H - B - (H - B - T) * y / ymax
    svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
           f'<rect width="{W}" height="{H}" fill="white"/>',
           f'<text x="{W / 2}" y="18" text-anchor="middle">Resident memory of a 10-minute scan (18,000 frames, 640x480)</text>']
    for k in range(0, int(xmax) + 1):
        svg.append(f'<line x1="{sx(k)}" y1="{H - B}" x2="{sx(k)}" y2="{H - B + 4}" stroke="black"/>')
        svg.append(f'<text x="{sx(k)}" y="{H - B + 16}" text-anchor="middle">{k}</text>')
    step = 50 if ymax > 150 else 10
    for v in range(0, int(ymax) + 1, step):
        svg.append(f'<line x1="{L}" y1="{sy(v)}" x2="{W - R}" y2="{sy(v)}" stroke="#ddd"/>')
        svg.append(f'<text x="{L - 6}" y="{sy(v) + 4}" text-anchor="end">{v}</text>')
    svg.append(f'<line x1="{L}" y1="{H - B}" x2="{W - R}" y2="{H - B}" stroke="black"/>')
    svg.append(f'<text x="{W / 2}" y="{H - 6}" text-anchor="middle">minutes of the scan (30 frames/s)</text>')
    svg.append(f'<text x="14" y="{H / 2}" text-anchor="middle" transform="rotate(-90 14 {H / 2})">RSS, MiB</text>')
    for i, (label, pts) in enumerate(series):
        c = COLOURS[i % len(COLOURS)]
        svg.append(f'<polyline fill="none" stroke="{c}" stroke-width="2" points="' +
                   " ".join(f"{sx(x):.1f},{sy(y):.1f}" for x, y in pts) + '"/>')
        svg.append(f'<text x="{L + 10}" y="{T + 16 + 16 * i}" fill="{c}">{label}: {pts[-1][1]:.0f} MiB at the end</text>')
    svg.append("</svg>")
    with open(out, "w") as f:
        f.write("\n".join(svg) + "\n")


if __name__ == "__main__":
    main()
