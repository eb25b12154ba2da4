#!/usr/bin/env python3
"""The Python module against the CLI on the same scan (issue 23's targets).

  iterate      decoding every frame in Python (for frame in objscan.open_scan(scan),
               touching frame.depth and frame.color) against the CLI's decoding:
               the median FrameSource::next time per frame that
               `objscan reconstruct --no-prefetch` reports (median_ms.decode,
               first 100 frames),
               and the wall time of `objscan info` (decode + depth statistics).
  reconstruct  objscan.reconstruct(scan, out, **options) against
               `objscan reconstruct scan -o out` with the same options
               (frames/s from report.json and wall time).

Runs alternate A, B, A, B (other work shares the machine). Needs the module
(PYTHONPATH=build/python) and the CLI (--objscan). Example:

  PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py \\
      --scan ../shared/data/7scenes-redkitchen --objscan build/apps/objscan/objscan
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import tempfile
import time

import objscan


def python_iterate(scan_path, frames):
    scan = objscan.open_scan(scan_path, last=frames - 1)
    per_frame = []
    start = time.perf_counter()
    it = iter(scan)
    while True:
        t0 = time.perf_counter()
        try:
            frame = next(it)
        except StopIteration:
            break
        frame.depth, frame.color  # the arrays (views)
        per_frame.append(1000 * (time.perf_counter() - t0))
    return time.perf_counter() - start, statistics.median(per_frame), len(per_frame)


def cli_info(binary, scan_path, frames):
    start = time.perf_counter()
    subprocess.run([binary, "info", str(scan_path), "--last", str(frames - 1), "--json"], check=True,
                   capture_output=True)
    return time.perf_counter() - start


def cli_decode_median(binary, scan_path, frames, out):
    """The median decode time per frame of `objscan reconstruct --no-prefetch` (over
    at most the first 100 frames: decoding costs the same on every frame, tracking
    all of them would only cost time)."""
    r = subprocess.run([binary, "reconstruct", str(scan_path), "--last", str(min(frames, 100) - 1), "--no-prefetch",
                        "--no-mesh", "--json", "-o", str(out)], capture_output=True, text=True)
    return json.loads(r.stdout)["median_ms"]["decode"]


def reconstruct_pair(binary, scan_path, frames, workdir, k):
    t0 = time.perf_counter()
    py = objscan.reconstruct(scan_path, workdir / f"py{k}", last=frames - 1)
    py_wall = time.perf_counter() - t0
    t0 = time.perf_counter()
    subprocess.run([binary, "reconstruct", str(scan_path), "--last", str(frames - 1), "-o", str(workdir / f"cli{k}")],
                   check=True, capture_output=True)
    cli_wall = time.perf_counter() - t0
    cli = json.loads((workdir / f"cli{k}" / "report.json").read_text())
    return py_wall, py.report["frames_per_second"], cli_wall, cli["frames_per_second"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scan", default="../shared/data/7scenes-redkitchen")
    ap.add_argument("--objscan", default="build/apps/objscan/objscan")
    ap.add_argument("--frames", type=int, default=500, help="frames to decode")
    ap.add_argument("--reconstruct-frames", type=int, default=200, help="frames to reconstruct (0: skip)")
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        work = pathlib.Path(tmp)
        rows = []
        for k in range(a.repeats):
            py_total, py_median, n = python_iterate(a.scan, a.frames)
            info_total = cli_info(a.objscan, a.scan, a.frames)
            cli_median = cli_decode_median(a.objscan, a.scan, a.frames, work / f"d{k}")
            rows.append((py_total, py_median, info_total, cli_median))
            print(f"iterate {k}: python {py_total:.2f} s for {n} frames (median {py_median:.2f} ms/frame); "
                  f"objscan info {info_total:.2f} s; CLI decode median {cli_median:.2f} ms/frame", flush=True)
        py_total, py_median, info_total, cli_median = (statistics.median(c) for c in zip(*rows))
        print(f"iterate: python median {py_median:.2f} ms/frame vs CLI decode {cli_median:.2f} ms/frame "
              f"({100 * (py_median / cli_median - 1):+.1f}%); python {py_total:.2f} s vs objscan info {info_total:.2f} s")
        if a.reconstruct_frames:
            runs = [reconstruct_pair(a.objscan, a.scan, a.reconstruct_frames, work, k) for k in range(a.repeats)]
            for k, (pw, pf, cw, cf) in enumerate(runs):
                print(f"reconstruct {k}: python {pw:.1f} s ({pf:.2f} frames/s), CLI {cw:.1f} s ({cf:.2f} frames/s)")
            pw, pf, cw, cf = (statistics.median(c) for c in zip(*runs))
            print(f"reconstruct: python {pf:.2f} frames/s vs CLI {cf:.2f} frames/s ({100 * (pf / cf - 1):+.1f}%); "
                  f"wall {pw:.1f} s vs {cw:.1f} s")


if __name__ == "__main__":
    main()
