#!/usr/bin/python3
"""The benchmark peer of bench_tsdf: Open3D 0.16 (Debian's python3-open3d, CPU,
OpenMP on both cores) on the same 7-Scenes redkitchen frames, with the same
definitions, side by side with objscan's numbers and their ratio.

  integrate   one 640x480 frame into a volume that already holds frames 0-39
              (steady state: frames 0-39 cycled), ms per frame
  raycast     the model of frames 0-99 from their poses, 640x480 and 320x240
  mesh        marching cubes of the volume of all 500 frames

Open3D is a peer only, never a dependency of objscan. Run from the source tree:
  bench/open3d_tsdf.py [--bench build/bench/bench_tsdf] [--mesh-frames 500]
"""
import argparse
import json
import os
import subprocess
import sys
import time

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
    sys.exit("open3d_tsdf.py: Open3D is not installed (apt-get install python3-open3d; use /usr/bin/python3)")

VOXEL_M = 3.0 / 512.0  # Open3D's reconstruction system, as objscan's defaults
TRUNC_M = 0.04
DEPTH_MAX_M = 3.0
DEPTH_SCALE = 1000.0
CYCLE = 40  # steady-state integration cycles frames 0-39
RAYCAST_FRAMES = 100


def project_to_so3(m):
    u, _, vt = np.linalg.svd(m[:3, :3])
    r = u @ vt
    if np.linalg.det(r) < 0:
        u[:, -1] *= -1
        r = u @ vt
    out = m.copy()
    out[:3, :3] = r
    return out


def load_frames(folder, n):
    """Depth (uint16 mm, 65535 -> 0), colour, and world_from_camera of the first n frames."""
    return [(depth, color, project_to_so3(np.loadtxt(stem + ".pose.txt")))
            for stem, depth, color in read_frames(folder, n)]


def intrinsics(folder):
    k = np.loadtxt(os.path.join(folder, "camera-intrinsics.txt"))
    return k


def median_ms(fn, repeats):
    times = []
    for i in range(repeats):
        t0 = time.perf_counter()
        fn(i)
        times.append((time.perf_counter() - t0) * 1000.0)
    return float(np.median(times))


# --- legacy ScalableTSDFVolume ------------------------------------------------------------

def scalable_volume(voxel_m):
    return o3d.pipelines.integration.ScalableTSDFVolume(
        voxel_length=voxel_m, sdf_trunc=TRUNC_M, color_type=o3d.pipelines.integration.TSDFVolumeColorType.RGB8)


def legacy_rgbd(frame):
    depth, color, _ = frame
    return o3d.geometry.RGBDImage.create_from_color_and_depth(
        o3d.geometry.Image(color), o3d.geometry.Image(depth), depth_scale=DEPTH_SCALE, depth_trunc=DEPTH_MAX_M,
        convert_rgb_to_intensity=False)


def bench_scalable(frames, k, voxel_m, repeats):
    intr = o3d.camera.PinholeCameraIntrinsic(640, 480, k[0, 0], k[1, 1], k[0, 2], k[1, 2])
    rgbd = [legacy_rgbd(f) for f in frames[:CYCLE]]
    vol = scalable_volume(voxel_m)
    for i in range(CYCLE):
        vol.integrate(rgbd[i], intr, np.linalg.inv(frames[i][2]))
    return median_ms(lambda i: vol.integrate(rgbd[i % CYCLE], intr, np.linalg.inv(frames[i % CYCLE][2])), repeats)


def mesh_scalable(frames, k):
    intr = o3d.camera.PinholeCameraIntrinsic(640, 480, k[0, 0], k[1, 1], k[0, 2], k[1, 2])
    vol = scalable_volume(VOXEL_M)
    for f in frames:
        vol.integrate(legacy_rgbd(f), intr, np.linalg.inv(f[2]))
    t0 = time.perf_counter()
    mesh = vol.extract_triangle_mesh()
    return (time.perf_counter() - t0) * 1000.0, len(mesh.triangles)


# --- tensor VoxelBlockGrid (CPU) ------------------------------------------------------------

class Vbg:
    def __init__(self, k, voxel_m):
        self.dev = o3c.Device("CPU:0")
        self.k = o3c.Tensor(k, o3c.float64)
        self.voxel_m = voxel_m
        self.grid = o3d.t.geometry.VoxelBlockGrid(
            attr_names=("tsdf", "weight", "color"), attr_dtypes=(o3c.float32, o3c.float32, o3c.float32),
            attr_channels=((1), (1), (3)), voxel_size=voxel_m, block_resolution=8, block_count=100000,
            device=self.dev)

    def images(self, frame):
        depth, color, pose = frame
        return (o3d.t.geometry.Image(o3c.Tensor(depth)), o3d.t.geometry.Image(o3c.Tensor(color)),
                o3c.Tensor(np.linalg.inv(pose), o3c.float64))

    def integrate(self, imgs):
        depth, color, ext = imgs
        mult = TRUNC_M / self.voxel_m
        coords = self.grid.compute_unique_block_coordinates(depth, self.k, ext, DEPTH_SCALE, DEPTH_MAX_M, mult)
        self.grid.integrate(coords, depth, color, self.k, ext, DEPTH_SCALE, DEPTH_MAX_M, mult)

    def raycast(self, ext, width, height, k):
        hm = self.grid.hashmap()
        keys = hm.key_tensor()[hm.active_buf_indices()]  # active keys only (README: else it crashes)
        return self.grid.ray_cast(keys, o3c.Tensor(k, o3c.float64), ext, width, height,
                                  render_attributes=["depth", "normal", "color"], depth_scale=DEPTH_SCALE,
                                  depth_min=0.1, depth_max=DEPTH_MAX_M, weight_threshold=1,
                                  trunc_voxel_multiplier=TRUNC_M / self.voxel_m)


def bench_vbg_integrate(frames, k, voxel_m, repeats):
    vbg = Vbg(k, voxel_m)
    imgs = [vbg.images(f) for f in frames[:CYCLE]]
    for im in imgs:
        vbg.integrate(im)
    return median_ms(lambda i: vbg.integrate(imgs[i % CYCLE]), repeats)


def bench_vbg_raycast(frames, k, repeats):
    vbg = Vbg(k, VOXEL_M)
    for f in frames[:RAYCAST_FRAMES]:
        vbg.integrate(vbg.images(f))
    out = {}
    for w, h in ((640, 480), (320, 240)):
        s = w / 640.0
        ks = k.copy()
        ks[0, 0] *= s
        ks[1, 1] *= s
        ks[0, 2] = (k[0, 2] + 0.5) * s - 0.5
        ks[1, 2] = (k[1, 2] + 0.5) * s - 0.5
        exts = [o3c.Tensor(np.linalg.inv(frames[i][2]), o3c.float64) for i in range(0, RAYCAST_FRAMES, 10)]
        out[(w, h)] = median_ms(lambda i: vbg.raycast(exts[i % len(exts)], w, h, ks), repeats)
    return out


def mesh_vbg(frames, k):
    vbg = Vbg(k, VOXEL_M)
    for f in frames:
        vbg.integrate(vbg.images(f))
    t0 = time.perf_counter()
    mesh = vbg.grid.extract_triangle_mesh(weight_threshold=1.0)
    return (time.perf_counter() - t0) * 1000.0, mesh.triangle.indices.shape[0]


# --- objscan ------------------------------------------------------------

def objscan_numbers(bench, repetitions, mesh):
    cmd = [bench, "--benchmark_format=json", f"--benchmark_repetitions={repetitions}",
           "--benchmark_report_aggregates_only=true",
           "--benchmark_filter=BM_Integrate/(0|4000)/0|BM_Raycast/(640/480|320/240)/0/"
           + ("|BM_MarchingCubes/0" if mesh else "")]
    res = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    out = {}
    for b in res["benchmarks"]:
        if b.get("aggregate_name") == "median":
            out[b["run_name"]] = (b["real_time"], b)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--data", default=os.path.join(os.path.dirname(root), "shared", "data", "7scenes-redkitchen"))
    ap.add_argument("--bench", default=os.path.join(root, "build", "bench", "bench_tsdf"))
    ap.add_argument("--mesh-frames", type=int, default=500, help="frames fused before marching cubes (0: skip)")
    ap.add_argument("--repeats", type=int, default=10, help="timed repetitions per Open3D stage (median)")
    a = ap.parse_args()
    frames = load_frames(a.data, max(a.mesh_frames, RAYCAST_FRAMES))
    k = intrinsics(a.data)
    print(f"Open3D {o3d.__version__}, OMP_NUM_THREADS={os.environ['OMP_NUM_THREADS']}; {len(frames)} frames of {a.data}",
          flush=True)
    o3d_ms = {}
    for voxel_um, voxel_m in ((0, VOXEL_M), (4000, 0.004)):
        o3d_ms[f"integrate/{voxel_um}/scalable"] = bench_scalable(frames, k, voxel_m, a.repeats)
        o3d_ms[f"integrate/{voxel_um}/vbg"] = bench_vbg_integrate(frames, k, voxel_m, a.repeats)
    for (w, h), ms in bench_vbg_raycast(frames, k, a.repeats).items():
        o3d_ms[f"raycast/{w}x{h}/vbg"] = ms
    if a.mesh_frames:
        o3d_ms["mesh/scalable"], tri_s = mesh_scalable(frames[: a.mesh_frames], k)
        o3d_ms["mesh/vbg"], tri_v = mesh_vbg(frames[: a.mesh_frames], k)
        print(f"Open3D meshes: ScalableTSDFVolume {tri_s} triangles, VoxelBlockGrid {tri_v} triangles")
    ours = objscan_numbers(a.bench, 3, a.mesh_frames > 0)

    def our(name):
        return ours[name][0] if name in ours else float("nan")

    rows = [
        ("integrate 640x480, 5.86 mm", our("BM_Integrate/0/0/real_time"), "integrate/0/scalable", "integrate/0/vbg"),
        ("integrate 640x480, 4 mm", our("BM_Integrate/4000/0/real_time"), "integrate/4000/scalable",
         "integrate/4000/vbg"),
        ("raycast 640x480", our("BM_Raycast/640/480/0/1/real_time"), None, "raycast/640x480/vbg"),
        ("raycast 320x240", our("BM_Raycast/320/240/0/1/real_time"), None, "raycast/320x240/vbg"),
        ("raycast 320x240, no colour", our("BM_Raycast/320/240/0/0/real_time"), None, "raycast/320x240/vbg"),
    ]
    if a.mesh_frames:
        rows.append(("marching cubes, whole kitchen", our("BM_MarchingCubes/0/real_time"), "mesh/scalable",
                     "mesh/vbg"))
    print(f"\n{'stage':32} {'objscan ms':>11} {'Scalable ms':>12} {'ratio':>7} {'VBG ms':>9} {'ratio':>7}")
    for name, ms, scal, vbg in rows:
        s = o3d_ms.get(scal, float("nan")) if scal else float("nan")
        v = o3d_ms.get(vbg, float("nan"))
        print(f"{name:32} {ms:11.1f} {s:12.1f} {s / ms:7.1f} {v:9.1f} {v / ms:7.1f}")
    print("ratio = Open3D time / objscan time (objscan: median of 3 repetitions; Open3D: median of "
          f"{a.repeats})")
    if "BM_MarchingCubes/0/real_time" in ours:
        print(f"objscan mesh: {int(ours['BM_MarchingCubes/0/real_time'][1]['triangles'])} triangles")


if __name__ == "__main__":
    main()
