#!/usr/bin/python3
"""The benchmark peer of `objscan reconstruct` (issue 5): Open3D 0.16 (Debian's
python3-open3d, CPU, OMP_NUM_THREADS=2, passive waiting) on the same
7-Scenes redkitchen frames, or with --synth on a synthetic scan that
`objscan synth` renders (tabletop orbit, Carmine noise, 300 frames), side by
side with objscan: ATE RMSE against the ground truth (through `objscan eval
traj`) and frames per second.

  open3d legacy hybrid   o3d.pipelines.odometry.compute_rgbd_odometry with
                         RGBDOdometryJacobianFromHybridTerm, frame to frame,
                         chained (as Open3D's reconstruction system's
                         make_fragments does); Open3D's default OdometryOption
  open3d tensor f2m      o3d.t.pipelines.slam.Model, CPU: integrate, raycast
                         (synthesize_model_frame), point-to-plane odometry of
                         the frame against the raycast, 3 levels x [6, 3, 1]
                         iterations, as Model.track_frame_to_model /
                         dense_slam.py. Debian's build has no IPP, so
                         track_frame_to_model itself fails on CPU
                         (../shared/data/README.md): the same steps are done
                         here with a numpy pyramid (2x2 subsampling) and the
                         single-level compute_odometry_result_point_to_plane.
  objscan reconstruct    the CLI on the same frames (--max-frames), its
                         report.json's frames/s (decoding included)

Open3D is a peer only, never a dependency of objscan. Run from the source tree:
  bench/open3d_odometry.py [--objscan build/apps/objscan/objscan] [--max-frames 200] [--synth]
"""
import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile
import time
import zipfile

# Open3D's OpenMP threads busy-wait by default: on a shared 2-core machine that
# slows everything down (../shared/data/README.md). Set before importing it.
os.environ.setdefault("OMP_NUM_THREADS", "2")
os.environ.setdefault("OMP_WAIT_POLICY", "passive")

import numpy as np  # noqa: E402

try:
    import open3d as o3d  # noqa: E402
    import open3d.core as o3c  # noqa: E402
    from sevenscenes_frames import read_frames  # noqa: E402
except ImportError:
    sys.exit("open3d_odometry.py: Open3D is not installed (apt-get install python3-open3d; use /usr/bin/python3)")

VOXEL_M = 3.0 / 512.0  # dense_slam.py's default, as objscan's
DEPTH_SCALE = 1000.0
DEPTH_MAX_M = 3.0
TRUNC_MULT = 8.0  # dense_slam.py: trunc = 8 voxels


def load_frames(folder, n):
    """Depth (uint16 mm, 65535 -> 0) and colour of the first n frames, with their numbers."""
    return [(int(os.path.basename(stem)[len("frame-"):]), depth, color)
            for stem, depth, color in read_frames(folder, n)]


def synth_zip_frames(scan):
    """The frames (as load_frames gives them) and K of an `objscan synth` zip, extracted
    beside it (scan.zip -> scan/; the camera from scan.synth.json)."""
    folder = scan[: -len(".zip")]
    with zipfile.ZipFile(scan) as z:
        z.extractall(folder)
    frames = []
    for depth_path in sorted(glob.glob(os.path.join(folder, "depth", "*.png"))):
        stem = os.path.basename(depth_path)[: -len(".png")]
        depth = np.asarray(o3d.io.read_image(depth_path)).astype(np.uint16)  # mm, 0 = none
        color = np.asarray(o3d.io.read_image(os.path.join(folder, "rgb", stem + ".jpg")))
        frames.append((int(stem.split("-")[0]), depth, color))
    cam = json.load(open(folder + ".synth.json"))["camera"]
    k = np.array([[cam["fx"], 0, cam["cx"]], [0, cam["fy"], cam["cy"]], [0, 0, 1]])
    return frames, k


def synth_scan(objscan, n, folder):
    """Renders a synthetic scan (objscan synth's defaults, n frames) into folder; returns
    (the zip, its ground truth .log, the frames as load_frames gives them, K)."""
    scan = os.path.join(folder, "synth.zip")
    subprocess.run([objscan, "synth", "--frames", str(n), "-o", scan], check=True, capture_output=True)
    frames, k = synth_zip_frames(scan)
    return scan, os.path.join(folder, "synth.gt.log"), frames, k


def write_log(path, numbers, poses):
    """Redwood / Open3D .log: 'id id frame' then the 4x4 world_from_camera."""
    with open(path, "w") as f:
        for n, p in zip(numbers, poses):
            f.write(f"{n} {n} {n + 1}\n")
            for row in p:
                f.write(" ".join(f"{v:.9f}" for v in row) + "\n")


# --- Open3D legacy hybrid odometry, frame to frame ---------------------------------------

def legacy_hybrid(frames, k, depth_scale=DEPTH_SCALE, failed=None):
    """Chained frame-to-frame hybrid odometry over frames (number, depth uint16, colour); a pair
    that Open3D reports failed is chained as no motion (as make_fragments does) and its frame
    number appended to `failed` when given. Returns (poses, pairs per second, failed pairs)."""
    h, w = frames[0][1].shape
    intr = o3d.camera.PinholeCameraIntrinsic(w, h, k[0, 0], k[1, 1], k[0, 2], k[1, 2])
    option = o3d.pipelines.odometry.OdometryOption()
    jac = o3d.pipelines.odometry.RGBDOdometryJacobianFromHybridTerm()

    def rgbd(f):
        return o3d.geometry.RGBDImage.create_from_color_and_depth(
            o3d.geometry.Image(f[2]), o3d.geometry.Image(f[1]), depth_scale=depth_scale, depth_trunc=DEPTH_MAX_M,
            convert_rgb_to_intensity=True)

    poses, failures = [np.eye(4)], 0
    prev = rgbd(frames[0])
    t0 = time.perf_counter()
    for f in frames[1:]:
        cur = rgbd(f)
        ok, trans, _ = o3d.pipelines.odometry.compute_rgbd_odometry(cur, prev, intr, np.eye(4), jac, option)
        if not ok:
            failures += 1
            trans = np.eye(4)
            if failed is not None:
                failed.append(f[0])
        poses.append(poses[-1] @ trans)  # trans: prev_from_cur
        prev = cur
    return poses, (len(frames) - 1) / max(time.perf_counter() - t0, 1e-9), failures


# --- Open3D tensor frame-to-model SLAM (CPU) ---------------------------------------------

def vertex_map(depth_m, k):
    h, w = depth_m.shape
    u, v = np.meshgrid(np.arange(w, dtype=np.float32), np.arange(h, dtype=np.float32))
    x = (u - k[0, 2]) * depth_m / k[0, 0]
    y = (v - k[1, 2]) * depth_m / k[1, 1]
    return np.ascontiguousarray(np.stack([x, y, depth_m], axis=-1).astype(np.float32))


def normal_map(vtx):
    """Cross product of forward differences (Open3D's CreateNormalMap); 0 where invalid."""
    n = np.zeros_like(vtx)
    dx = vtx[:-1, 1:] - vtx[:-1, :-1]
    dy = vtx[1:, :-1] - vtx[:-1, :-1]
    c = np.cross(dx, dy)
    norm = np.linalg.norm(c, axis=-1, keepdims=True)
    valid = (vtx[:-1, :-1, 2] > 0) & (vtx[:-1, 1:, 2] > 0) & (vtx[1:, :-1, 2] > 0) & (norm[..., 0] > 0)
    n[:-1, :-1] = np.where(valid[..., None], c / np.maximum(norm, 1e-12), 0.0)
    return np.ascontiguousarray(n.astype(np.float32))


def scaled_k(k, level):
    s = 0.5 ** level
    ks = k.copy()
    ks[0, 0] *= s
    ks[1, 1] *= s
    ks[0, 2] = (k[0, 2] + 0.5) * s - 0.5
    ks[1, 2] = (k[1, 2] + 0.5) * s - 0.5
    return ks


def point_to_plane_multiscale(src_depth_m, tgt_depth_m, k, iterations=(6, 3, 1), depth_diff=0.07, huber=0.05):
    """Model.track_frame_to_model's PointToPlane multi-scale, pyramid by 2x2 subsampling."""
    levels = len(iterations)
    src = [src_depth_m[:: 2 ** l, :: 2 ** l] for l in range(levels)]
    tgt = [tgt_depth_m[:: 2 ** l, :: 2 ** l] for l in range(levels)]
    T = o3c.Tensor(np.eye(4), o3c.float64)
    result = None
    for l in reversed(range(levels)):
        kl = scaled_k(k, l)
        sv = o3c.Tensor(vertex_map(src[l], kl))
        tv_np = vertex_map(tgt[l], kl)
        tv, tn = o3c.Tensor(tv_np), o3c.Tensor(normal_map(tv_np))
        kt = o3c.Tensor(kl, o3c.float64)
        for _ in range(iterations[l]):
            result = o3d.t.pipelines.odometry.compute_odometry_result_point_to_plane(sv, tv, tn, kt, T, depth_diff, huber)
            T = result.transformation @ T
    return T.numpy(), result


def tensor_frame_to_model(frames, k):
    dev = o3c.Device("CPU:0")
    kt = o3c.Tensor(k, o3c.float64)
    model = o3d.t.pipelines.slam.Model(VOXEL_M, 16, 40000, o3c.Tensor(np.eye(4)), dev)
    inp = o3d.t.pipelines.slam.Frame(480, 640, kt, dev)
    ray = o3d.t.pipelines.slam.Frame(480, 640, kt, dev)
    poses = []
    T = np.eye(4)
    times = {"track": [], "integrate": [], "raycast": []}
    t_start = time.perf_counter()
    for i, (_, depth, color) in enumerate(frames):
        inp.set_data_from_image("depth", o3d.t.geometry.Image(o3c.Tensor(depth)))
        inp.set_data_from_image("color", o3d.t.geometry.Image(o3c.Tensor(color)))
        if i > 0:
            t0 = time.perf_counter()
            src = depth.astype(np.float32) / DEPTH_SCALE
            src[src > DEPTH_MAX_M] = 0.0
            tgt = ray.get_data_as_image("depth").as_tensor().numpy()[..., 0].astype(np.float32) / DEPTH_SCALE
            delta, _ = point_to_plane_multiscale(src, tgt, k)
            T = T @ delta  # delta: model camera (previous pose) from the frame
            times["track"].append(time.perf_counter() - t0)
        model.update_frame_pose(i, o3c.Tensor(T))
        poses.append(T.copy())
        t0 = time.perf_counter()
        model.integrate(inp, DEPTH_SCALE, DEPTH_MAX_M, TRUNC_MULT)
        times["integrate"].append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        model.synthesize_model_frame(ray, DEPTH_SCALE, 0.1, DEPTH_MAX_M, TRUNC_MULT, False)
        times["raycast"].append(time.perf_counter() - t0)
    fps = len(frames) / (time.perf_counter() - t_start)
    return poses, fps, {n: 1e3 * float(np.median(v)) for n, v in times.items() if v}


# --- objscan ----------------------------------------------------------------------------

def ate_cm(objscan, gt, est):
    out = subprocess.run([objscan, "eval", "traj", "--gt", gt, "--est", est, "--associate", "index", "--json"],
                         check=True, capture_output=True, text=True).stdout
    return 100.0 * json.loads(out)["ate_m"]["rmse"]


def objscan_reconstruct(objscan, data, n, outdir):
    r = subprocess.run([objscan, "reconstruct", data, "--max-frames", str(n), "--no-mesh", "-o", outdir],
                       capture_output=True, text=True)
    report = json.load(open(os.path.join(outdir, "report.json")))
    return report, r.returncode


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--data", default=os.path.join(os.path.dirname(root), "shared", "data", "7scenes-redkitchen"))
    ap.add_argument("--objscan", default=os.path.join(root, "build", "apps", "objscan", "objscan"))
    ap.add_argument("--max-frames", type=int, default=500, help="the first N frames of the sequence")
    ap.add_argument("--skip-legacy", action="store_true")
    ap.add_argument("--skip-tensor", action="store_true")
    ap.add_argument("--synth", action="store_true", help="a synthetic scan (300 frames or --max-frames) instead")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="objscan-o3d-odometry-")
    if a.synth:
        data, gt, frames, k = synth_scan(a.objscan, min(a.max_frames, 300), tmp)
        what = "synthetic tabletop orbit (objscan synth, Carmine noise)"
    else:
        data, gt, frames = a.data, a.data, load_frames(a.data, a.max_frames)
        k = np.loadtxt(os.path.join(a.data, "camera-intrinsics.txt"))
        what = "7-Scenes redkitchen"
    numbers = [f[0] for f in frames]
    print(f"Open3D {o3d.__version__}, OMP_NUM_THREADS={os.environ['OMP_NUM_THREADS']}; {len(frames)} frames of {data}",
          flush=True)
    rows = []
    report, code = objscan_reconstruct(a.objscan, data, len(frames), os.path.join(tmp, "objscan"))
    status = report["status"] + ("" if report["status"] == "success" else f" at {report['lost_at']}")
    rows.append(("objscan reconstruct (hybrid, f2m)", ate_cm(a.objscan, gt, os.path.join(tmp, "objscan",
                                                                                      "trajectory.log")),
                 report["frames_per_second"], f"{status}; {report['frames']['tracked']} tracked"))
    print(f"objscan: {rows[-1]}", flush=True)
    if not a.skip_legacy:
        poses, fps, failures = legacy_hybrid(frames, k)
        est = os.path.join(tmp, "legacy.log")
        write_log(est, numbers, poses)
        rows.append(("Open3D legacy hybrid (f2f)", ate_cm(a.objscan, gt, est), fps, f"{failures} failed pairs"))
        print(f"legacy: {rows[-1]}", flush=True)
    if not a.skip_tensor:
        poses, fps, ms = tensor_frame_to_model(frames, k)
        est = os.path.join(tmp, "tensor.log")
        write_log(est, numbers, poses)
        rows.append(("Open3D tensor SLAM (f2m, CPU)", ate_cm(a.objscan, gt, est), fps,
                     ", ".join(f"{n} {v:.0f} ms" for n, v in ms.items())))
        print(f"tensor: {rows[-1]}", flush=True)
    print(f"\n{'system':36} {'ATE cm':>7} {'frames/s':>9}  notes")
    for name, ate, fps, note in rows:
        print(f"{name:36} {ate:7.2f} {fps:9.2f}  {note}")
    print(f"({len(frames)} frames of {what}, 640x480; ATE RMSE after se3 alignment, by frame index; "
          f"outputs in {tmp})")


if __name__ == "__main__":
    main()
