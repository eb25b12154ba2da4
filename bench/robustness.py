#!/usr/bin/python3
"""Robustness benchmark of issue 19: which scans each system tracks, and how well.

Three systems on the same cases, one table:
  objscan fast    `objscan reconstruct SCAN --stride K` (frame to model, recovery)
  objscan hifi    `objscan reconstruct SCAN --stride K --pipeline hifi`
  Open3D legacy   Open3D 0.16's legacy hybrid RGB-D odometry, frame to frame,
                  chained (bench/open3d_odometry.py: the peer of issue 5)

Cases: synthetic object scans (`objscan synth --scene object[-textureless]
--path object`: a model aeroplane filling ~15% of the image under a ceiling
beyond the 3 m depth range, 600 frames = one 20-s loop at 30 Hz) at 30, 15,
10, 7.5 and 5 frames/s (strides 1, 2, 3, 4, 6 of the same scan); the `fast`
path (speed grows until no tracker can follow: an honest `lost` is the right
answer there); 7-Scenes redkitchen at strides 1, 2, 4, 6, 8; ICL-NUIM
livingroom1 at strides 1, 2, 4; and every other real recording in
../shared/data (handheld-cup-realsense, open3d-testdata RGBD, 3dmatch-frames,
the TUM fr1/xyz pairs).

Per row and system: tracked / partial / lost (at which frame, why) and the ATE
RMSE (cm, `objscan eval traj`, pairing by frame number) where the case has
ground truth; a 2-frame case reports the error of its one step. A run
succeeds when its status is success or partial (every frame tracked, or gaps
reported and skipped) and, with ground truth, its ATE is at most --max-ate-cm
(5); Open3D "fails" a pair only when it says so, so its success is its ATE.
On the `fast` path the right answer is an honest loss: success there is being
reported lost or partial with the tracked part within the bound.

  /usr/bin/python3 bench/robustness.py [--objscan build/apps/objscan/objscan]
      [--work DIR] [--resume] [--json out.json] [--only SUBSTRING] [--skip-open3d]

--resume reuses the results already in --work (one JSON per case and system).
The whole run takes about an hour on 2 cores (Open3D ~0.4 s per pair).
"""
import argparse
import glob
import json
import os
import shutil
import subprocess
import sys
import time

os.environ.setdefault("OMP_NUM_THREADS", "2")
os.environ.setdefault("OMP_WAIT_POLICY", "passive")

import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bench"))


class Case:
    """One row: a scan (made on demand), a stride, where its ground truth is and how
    Open3D reads its frames."""

    def __init__(self, name, scan, stride=1, gt=None, frames=None, expect_loss=False):
        self.name, self.scan, self.stride, self.gt = name, scan, stride, gt
        self.frames = frames  # () -> (list of (number, depth uint16, colour), K, depth units per m)
        self.expect_loss = expect_loss

    def key(self):
        return "".join(c if c.isalnum() else "_" for c in self.name)


# --- the scans ---------------------------------------------------------------------------

def synth(objscan, work, scene, path, frames):
    """Renders (once) a synthetic scan; returns the zip, its ground truth is beside it."""
    scan = os.path.join(work, "scans", f"{scene}-{path}-{frames}.zip")
    if not os.path.exists(scan):
        os.makedirs(os.path.dirname(scan), exist_ok=True)
        subprocess.run([objscan, "synth", "--scene", scene, "--path", path, "--frames", str(frames), "-o", scan],
                       check=True, capture_output=True)
    return scan


def read_png(path):
    import open3d as o3d
    return np.asarray(o3d.io.read_image(path))


def redwood_frames(scan):
    import open3d_odometry as peer
    frames, k = peer.synth_zip_frames(scan)
    return frames, k, 1000.0


def seven_scenes_frames(folder):
    import open3d_odometry as peer
    k = np.loadtxt(glob.glob(os.path.join(folder, "**", "camera-intrinsics.txt"), recursive=True)[0])
    return peer.load_frames(folder, None), k, 1000.0


def open3d_layout_frames(folder, intrinsic_json):
    color = "image" if os.path.isdir(os.path.join(folder, "image")) else "color"
    out = []
    for d in sorted(glob.glob(os.path.join(folder, "depth", "*.png"))):
        stem = os.path.basename(d)[: -len(".png")]
        c = glob.glob(os.path.join(folder, color, stem + ".*"))[0]
        out.append((int(stem), read_png(d).astype(np.uint16), read_png(c)))
    if intrinsic_json:
        m = json.load(open(intrinsic_json))["intrinsic_matrix"]
        k = np.array(m, dtype=float).reshape(3, 3).T  # column-major
    else:
        k = np.array([[525.0, 0, 319.5], [0, 525.0, 239.5], [0, 0, 1]])
    return out, k, 1000.0


def tum_pair(work, case_dir):
    """A TUM RGB-D folder (rgb.txt, depth.txt, groundtruth.txt) of one fr1/xyz pair."""
    name = os.path.basename(case_dir)
    out = os.path.join(work, "scans", "tum-" + name)
    if not os.path.isdir(out):
        os.makedirs(out)
        lines = {"rgb": [], "depth": [], "gt": []}
        for i, which in enumerate(("prev", "curr")):
            t = 1.0 + i / 30.0
            for kind, src in (("rgb", f"img_{which}.png"), ("depth", f"dep_{which}.png")):
                os.makedirs(os.path.join(out, kind), exist_ok=True)
                shutil.copy(os.path.join(case_dir, src), os.path.join(out, kind, f"{t:.6f}.png"))
                lines[kind].append(f"{t:.6f} {kind}/{t:.6f}.png")
            lines["gt"].append(f"{t:.6f} " + open(os.path.join(case_dir, f"pose_{which}.txt")).read().strip())
        for kind, f in (("rgb", "rgb.txt"), ("depth", "depth.txt"), ("gt", "groundtruth.txt")):
            open(os.path.join(out, f), "w").write("\n".join(lines[kind]) + "\n")
    return out


def tum_frames(folder):
    out = []
    for i, line in enumerate(open(os.path.join(folder, "depth.txt"))):
        t, d = line.split()
        out.append((i, read_png(os.path.join(folder, d)).astype(np.uint16),
                    read_png(os.path.join(folder, "rgb", os.path.basename(d)))))
    k = np.array([[525.0, 0, 319.5], [0, 525.0, 239.5], [0, 0, 1]])
    return out, k, 5000.0


def make_cases(objscan, work, data):
    cases = []
    for scene, label in (("object", "synth object"), ("object-textureless", "synth object-textureless")):
        for stride, fps in ((1, "30"), (2, "15"), (3, "10"), (4, "7.5"), (6, "5")):
            def scan(scene=scene):
                return synth(objscan, work, scene, "object", 600)
            cases.append(Case(f"{label} {fps} fps", scan, stride, gt="scan",
                              frames=lambda scan=scan: redwood_frames(scan())))
    fast = lambda: synth(objscan, work, "tabletop", "fast", 300)  # noqa: E731
    cases.append(Case("synth fast path (must break)", fast, gt="scan", frames=lambda: redwood_frames(fast()),
                      expect_loss=True))
    kitchen = os.path.join(data, "7scenes-redkitchen")
    for stride in (1, 2, 4, 6, 8):
        cases.append(Case(f"7-Scenes redkitchen stride {stride}", lambda: kitchen, stride, gt="scan",
                          frames=lambda: seven_scenes_frames(kitchen)))
    icl = os.path.join(data, "icl-nuim-livingroom1-clean")
    for stride in (1, 2, 4):
        cases.append(Case(f"ICL-NUIM livingroom1 stride {stride}", lambda: icl, stride,
                          frames=lambda: open3d_layout_frames(icl, None)))
    cup = os.path.join(data, "handheld-cup-realsense")
    cases.append(Case("handheld-cup-realsense (still camera)", lambda: cup,
                      frames=lambda: open3d_layout_frames(cup, os.path.join(cup, "camera_intrinsic.json"))))
    rgbd = os.path.join(data, "open3d-testdata", "RGBD")
    cases.append(Case("open3d-testdata RGBD", lambda: rgbd, gt=os.path.join(rgbd, "trajectory.log"),
                      frames=lambda: open3d_layout_frames(rgbd, None)))
    match = os.path.join(data, "3dmatch-frames", "nvblox", "tests", "data", "3dmatch")
    cases.append(Case("3dmatch-frames (0, 1, 2, 116, 422)", lambda: match, gt="scan",
                      frames=lambda: seven_scenes_frames(match)))
    for c in ("case_1", "case_2"):
        d = os.path.join(data, "tum-fr1xyz-pairs", "examples", c)
        cases.append(Case(f"TUM fr1/xyz pair {c}", lambda d=d: tum_pair(work, d), gt="scan",
                          frames=lambda d=d: tum_frames(tum_pair(work, d))))
    return cases


# --- error against ground truth ----------------------------------------------------------

def read_log(path):
    poses, lines = {}, [l.split() for l in open(path) if l.strip()]
    for i in range(0, len(lines), 5):
        poses[int(lines[i][0])] = np.array([[float(v) for v in row] for row in lines[i + 1:i + 5]])
    return poses


def error_cm(objscan, gt, est_log):
    """(ATE RMSE in cm through `objscan eval traj`, None), or for a trajectory of two poses
    (ATE needs three) the translation error of its one step against a TUM ground truth,
    (cm, "one step"), or (None, why)."""
    r = subprocess.run([objscan, "eval", "traj", "--gt", gt, "--est", est_log, "--json"], capture_output=True,
                       text=True)
    if r.returncode == 0:
        return 100.0 * json.loads(r.stdout)["ate_m"]["rmse"], None
    est, g = read_log(est_log), tum_ground_truth(gt)
    if len(est) == 2 and g is not None:
        a, b = sorted(est)
        step_err = np.linalg.inv(np.linalg.inv(g[a]) @ g[b]) @ (np.linalg.inv(est[a]) @ est[b])
        return 100.0 * float(np.linalg.norm(step_err[:3, 3])), "one step"
    return None, (r.stderr.strip().splitlines() or ["eval failed"])[-1]


def tum_ground_truth(gt):
    """{frame position: world_from_camera} of a TUM folder's groundtruth.txt (one pose a frame,
    as tum_pair writes it), else None."""
    path = os.path.join(gt, "groundtruth.txt") if os.path.isdir(gt) else ""
    if not os.path.exists(path):
        return None
    out = {}
    for i, line in enumerate(l for l in open(path) if l.strip() and not l.startswith("#")):
        t, x, y, z, qx, qy, qz, qw = (float(v) for v in line.split())
        m = np.eye(4)
        m[:3, :3] = [[1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
                     [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
                     [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)]]
        m[:3, 3] = (x, y, z)
        out[i] = m
    return out


# --- the systems -------------------------------------------------------------------------

def run_objscan(objscan, case, pipeline, out):
    shutil.rmtree(out, ignore_errors=True)
    cmd = [objscan, "reconstruct", case.scan(), "-o", out, "--stride", str(case.stride)]
    if pipeline == "hifi":
        cmd += ["--pipeline", "hifi"]
    else:
        cmd += ["--no-mesh"]
    t0 = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True)
    seconds = time.perf_counter() - t0
    path = os.path.join(out, "report.json")
    if not os.path.exists(path):
        return {"status": "failed", "why": (r.stderr.strip() or f"exit {r.returncode}").splitlines()[-1],
                "seconds": seconds}
    rep = json.load(open(path))
    res = {"status": rep["status"], "seconds": seconds, "frames": rep["frames"]}
    if pipeline == "fast":
        if rep["status"] == "lost":
            res["lost_at"], res["why"] = rep["loss"]["frame"], rep["loss"]["reason"]
        res["gaps"] = len(rep.get("gaps", []))
    else:
        losses = rep.get("tracking_losses", [])
        if losses:
            res["lost_at"] = losses[0].get("frame")
            res["why"] = losses[0].get("reason")
        res["gaps"] = len(losses)
        res["unplaced"] = len(rep.get("unplaced", []))
    log = os.path.join(out, "trajectory.log")
    if case.gt and os.path.exists(log) and os.path.getsize(log) > 0:
        res["ate_cm"], res["ate_note"] = error_cm(objscan, gt_of(case), log)
    return res


def run_open3d(objscan, case, out):
    import open3d_odometry as peer
    frames, k, scale = case.frames()
    frames = frames[:: case.stride]
    failed = []
    t0 = time.perf_counter()
    poses, fps, failures = peer.legacy_hybrid(frames, k, depth_scale=scale, failed=failed)
    res = {"status": "success" if not failures else "lost", "seconds": time.perf_counter() - t0,
           "frames": {"read": len(frames)}, "pairs_per_second": fps}
    if failures:
        res["lost_at"], res["why"], res["failed_pairs"] = failed[0], "odometry failed", failures
    os.makedirs(out, exist_ok=True)
    log = os.path.join(out, "trajectory.log")
    peer.write_log(log, [f[0] for f in frames], poses)
    if case.gt:
        res["ate_cm"], res["ate_note"] = error_cm(objscan, gt_of(case), log)
    return res


def gt_of(case):
    if case.gt != "scan":
        return case.gt
    scan = case.scan()
    return scan[: -len(".zip")] + ".gt.log" if scan.endswith(".zip") else scan


def succeeded(case, res, max_ate_cm):
    ate = res.get("ate_cm")
    within = ate is None or ate <= max_ate_cm
    if case.expect_loss:
        return res["status"] in ("lost", "partial") and within
    if res["status"] not in ("success", "partial"):
        return False
    return within and (not case.gt or ate is not None)


def cell(case, res, max_ate_cm):
    if res is None:
        return "-"
    s = {"success": "tracked", "partial": "partial", "lost": "lost", "failed": "failed"}[res["status"]]
    if res.get("lost_at") is not None and res["status"] in ("lost", "partial"):
        s += f" at {res['lost_at']}"
    if res.get("gaps") and res["status"] != "lost":
        s += f", {res['gaps']} gap{'s' if res['gaps'] > 1 else ''}"
    if res.get("why") and res["status"] in ("lost", "failed"):
        s += f" ({res['why']})"
    if res.get("ate_cm") is not None:
        s += f", {res['ate_cm']:.2f}"
    if not succeeded(case, res, max_ate_cm):
        s = f"**{s}**"
    return s


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--objscan", default=os.path.join(ROOT, "build", "apps", "objscan", "objscan"))
    ap.add_argument("--data", default=os.environ.get("OBJSCAN_SHARED_DATA",
                                                     os.path.join(os.path.dirname(ROOT), "shared", "data")))
    ap.add_argument("--work", default="/tmp/objscan-robustness", help="scans and outputs (kept for --resume)")
    ap.add_argument("--resume", action="store_true", help="reuse results already in --work")
    ap.add_argument("--json", help="write all results here")
    ap.add_argument("--only", help="run the cases whose name contains this")
    ap.add_argument("--skip-open3d", action="store_true")
    ap.add_argument("--max-ate-cm", type=float, default=5.0, help="largest ATE of a success")
    a = ap.parse_args()
    objscan = os.path.abspath(a.objscan)
    os.makedirs(a.work, exist_ok=True)
    systems = ["fast", "hifi"] + ([] if a.skip_open3d else ["open3d"])
    cases = [c for c in make_cases(objscan, a.work, a.data) if not a.only or a.only in c.name]
    results = {}
    for case in cases:
        for system in systems:
            out = os.path.join(a.work, "runs", case.key(), system)
            cached = os.path.join(out, "result.json")
            if a.resume and os.path.exists(cached):
                res = json.load(open(cached))
            else:
                res = run_open3d(objscan, case, out) if system == "open3d" else run_objscan(objscan, case, system, out)
                os.makedirs(out, exist_ok=True)
                json.dump(res, open(cached, "w"), indent=1)
            results.setdefault(case.name, {})[system] = res
            print(f"{case.name:40} {system:7} {cell(case, res, a.max_ate_cm)} ({res['seconds']:.0f} s)",
                  file=sys.stderr, flush=True)
    names = {"fast": "objscan fast", "hifi": "objscan hifi", "open3d": "Open3D legacy"}
    print("| case | " + " | ".join(names[s] for s in systems) + " |")
    print("|---|" + "---|" * len(systems))
    for case in cases:
        print(f"| {case.name} | " + " | ".join(cell(case, results[case.name].get(s), a.max_ate_cm)
                                             for s in systems) + " |")
    summary = {}
    for s in systems:
        ok = sum(succeeded(c, results[c.name][s], a.max_ate_cm) for c in cases)
        ates = [results[c.name][s]["ate_cm"] for c in cases
                if results[c.name][s].get("ate_cm") is not None and not c.expect_loss]
        summary[s] = {"success": ok, "cases": len(cases), "median_ate_cm": float(np.median(ates)) if ates else None,
                      "ate_cases": len(ates)}
    print("| **success rate** | " + " | ".join(f"**{summary[s]['success']}/{len(cases)}**" for s in systems) + " |")
    print("| **median ATE, cm** | " + " | ".join(
        "-" if summary[s]["median_ate_cm"] is None else f"**{summary[s]['median_ate_cm']:.2f}** "
        f"(n={summary[s]['ate_cases']})" for s in systems) + " |")
    print(f"\nATE RMSE in cm (objscan eval traj, by frame number); bold: not a success (status lost or ATE over "
          f"{a.max_ate_cm:g} cm; on the fast path, not reported lost). Outputs in {a.work}.")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"results": results, "summary": summary, "max_ate_cm": a.max_ate_cm}, f, indent=1)


if __name__ == "__main__":
    main()
