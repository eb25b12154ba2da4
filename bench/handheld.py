#!/usr/bin/python3
"""Handheld benchmark of issue 21: synthetic handheld scans, objscan's handheld
pipeline against the stationary one on the same scans.

Cases: `objscan synth --path handheld --scene OBJECT --seed S` (600 frames,
20 s at 30 Hz, Carmine noise; a still camera, the object turned through 360
degrees by two hands in turn) for the mug, the bottle and the toy, seeds 1
and 2. Per case and mode (`--mode handheld`, `--mode stationary`):
  status      objscan reconstruct's status (tracked frames)
  ATE         camera-in-object ATE RMSE, mm (`objscan eval traj` against .gt.log)
  acc / comp  mesh accuracy (mean distance, mm) and completeness (share of the
              object's analytic surface within 5 mm), `objscan eval mesh
              --ref synth:OBJECT --threshold 0.005` (the reconstruction anchored
              to the ground truth's first pose, --anchor-gt, so mesh and
              reference share the object's frame)
  off         share of the mesh farther than 1 cm from the object (hands,
              table or noise: 1 - precision at 1 cm)
  fps         frames/s of the whole reconstruction loop (report.json)
and the mode detector's decision on the scan (auto).

  /usr/bin/python3 bench/handheld.py [--objscan build/apps/objscan/objscan]
      [--work DIR] [--frames 600] [--json out.json]
Takes about 10 minutes on 2 cores (rendering is most of it; scans are kept in
--work and reused).
"""
import argparse
import json
import os
import subprocess


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--objscan", default="build/apps/objscan/objscan")
    ap.add_argument("--work", default="/tmp/objscan-handheld-bench")
    ap.add_argument("--frames", type=int, default=600)
    ap.add_argument("--objects", default="mug,bottle,toy")
    ap.add_argument("--seeds", default="1,2")
    ap.add_argument("--json")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    rows = []
    for obj in a.objects.split(","):
        for seed in a.seeds.split(","):
            scan = f"{a.work}/{obj}-{seed}-{a.frames}.zip"
            if not os.path.exists(scan):
                r = run([a.objscan, "synth", "--path", "handheld", "--scene", obj, "--seed", seed,
                         "--frames", str(a.frames), "-o", scan])
                if r.returncode:
                    raise SystemExit(r.stderr)
            gt = scan[:-4] + ".gt.log"
            for mode in ["handheld", "stationary"]:
                out = f"{a.work}/{obj}-{seed}-{mode}"
                run([a.objscan, "reconstruct", scan, "-o", out, "--mode", mode, "--anchor-gt"])
                rep = json.load(open(f"{out}/report.json"))
                row = {"object": obj, "seed": int(seed), "mode": mode, "status": rep["status"],
                       "tracked": rep["frames"]["tracked"], "frames": rep["frames"]["read"],
                       "fps": rep["frames_per_second"]}
                t = run([a.objscan, "eval", "traj", "--gt", gt, "--est", f"{out}/trajectory.txt", "--json"])
                row["ate_mm"] = json.loads(t.stdout)["ate_m"]["rmse"] * 1000 if t.returncode == 0 else None
                mesh = f"{out}/mesh.ply" if os.path.exists(f"{out}/mesh.ply") else f"{out}/mesh.partial.ply"
                for thr, key in [("0.005", "m5"), ("0.01", "m10")]:
                    m = run([a.objscan, "eval", "mesh", "--ref", f"synth:{obj}", "--est", mesh, "--threshold", thr,
                             "--samples", "200000", "--no-crop", "--json"])
                    row[key] = json.loads(m.stdout) if m.returncode == 0 else None
                if mode == "handheld":
                    row["detected"] = rep.get("mode", {}).get("used")
                    d = run([a.objscan, "reconstruct", scan, "-o", out + "-auto", "--max-frames", "1", "--json"])
                    row["auto"] = json.loads(d.stdout)["mode"]["used"] if d.returncode in (0, 3) else None
                rows.append(row)
                print(json.dumps(row), flush=True)
    print(f"\n{'object':7} {'seed':>4} {'mode':10} {'status':8} {'tracked':>8} {'ATE mm':>7} {'acc mm':>7} "
          f"{'comp5':>6} {'off1cm':>7} {'fps':>6} {'auto':>10}")
    for r in rows:
        m5, m10 = r.get("m5"), r.get("m10")
        acc = f"{m5['accuracy_m']['mean'] * 1000:7.2f}" if m5 else "      -"
        comp = f"{m5['recall']:6.3f}" if m5 else "     -"
        off = f"{1 - m10['precision']:7.4f}" if m10 else "      -"
        ate = f"{r['ate_mm']:7.2f}" if r["ate_mm"] is not None else "      -"
        print(f"{r['object']:7} {r['seed']:4d} {r['mode']:10} {r['status']:8} {r['tracked']:4d}/{r['frames']:<4d}"
              f"{ate} {acc} {comp} {off} {r['fps']:6.1f} {r.get('auto') or '':>10}")
    if a.json:
        json.dump(rows, open(a.json, "w"), indent=1)


if __name__ == "__main__":
    main()
