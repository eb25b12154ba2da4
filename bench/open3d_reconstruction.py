#!/usr/bin/python3
"""Open3D 0.16's reconstruction system vs `objscan reconstruct --pipeline hifi`.

Both run on ../shared/data/icl-nuim-livingroom1-clean (211 frames, clean
depth, PrimeSense intrinsics 525/525/319.5/239.5). Open3D runs its
examples/reconstruction_system/run_system.py with the default config
(icp_method "color", global_registration "ransac", 100 frames per fragment,
voxel 5 cm), one process per stage (--make, --register, --refine,
--integrate) so that each stage is timed on its own. objscan runs
`objscan reconstruct <dataset> --pipeline hifi -o <out> --json --no-resume` (skipped with
a message if the binary does not accept --pipeline). The table gives time per
stage and total, the ratio, and the trajectory differences (ATE: RMSE of the
camera positions after a least-squares rigid alignment, Horn / Umeyama)
between the two trajectory.log files and against the reference shipped with
the data (test_scene/trajectory.log, Open3D's own output: a reference, not
ground truth).

Also, with --bench-scene (build/bench/bench_scene), objscan's stages 2-4
(layer scene) on Open3D's own fragments: the same input for both, so the
register / refine times compare directly, and the fragment poses are
compared with Open3D's (scene/refined_registration_optimized.json).

usage: /usr/bin/python3 bench/open3d_reconstruction.py [--objscan build/apps/objscan/objscan]
           [--bench-scene build/bench/bench_scene] [--work /tmp/o3d_recon] [--reuse]
           [--skip-open3d] [--skip-objscan]
The script sets OMP_NUM_THREADS=2 OMP_WAIT_POLICY=passive and nice -n 10 for
Open3D (see ../shared/data/README.md: busy-waiting OpenMP threads distort
the timing on a shared 2-core machine). --reuse takes the Open3D times and
trajectory of an earlier run in --work instead of running it again.
"""
import argparse, json, os, subprocess, sys, time
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SHARED = os.environ.get("OBJSCAN_SHARED_DATA", os.path.join(HERE, "..", "..", "shared", "data"))
DATASET = os.path.join(SHARED, "icl-nuim-livingroom1-clean")
O3D_SYSTEM = "/usr/lib/python3/dist-packages/open3d/examples/reconstruction_system/run_system.py"
STAGES = [("make", "fragments"), ("register", "register"), ("refine", "refine"), ("integrate", "integrate")]


def read_log(path):
    """Redwood .log: per frame a line 'i j n' then the 4x4 world_from_camera."""
    rows = [l.split() for l in open(path) if l.strip()]
    poses = []
    for k in range(0, len(rows) - 4, 5):
        poses.append(np.array([[float(x) for x in r] for r in rows[k + 1:k + 5]]))
    return poses


def ate_rmse(a, b):
    """RMSE of positions of b against a after the best rigid alignment (Horn 1987 / Umeyama 1991)."""
    n = min(len(a), len(b))
    if n < 3:
        return float("nan")
    p = np.array([T[:3, 3] for T in a[:n]])
    q = np.array([T[:3, 3] for T in b[:n]])
    mp, mq = p.mean(0), q.mean(0)
    U, _, Vt = np.linalg.svd((p - mp).T @ (q - mq))
    D = np.diag([1, 1, np.sign(np.linalg.det(U @ Vt))])
    R = U @ D @ Vt
    res = p - (q - mq) @ R.T - mp
    return float(np.sqrt((res ** 2).sum(1).mean()))


def has_joblib():
    """Open3D parallelises fragments / pairs with joblib (Debian: python3-joblib)."""
    ok = subprocess.run(["/usr/bin/python3", "-c", "import joblib"], capture_output=True).returncode == 0
    if not ok:
        print("joblib missing (apt-get install python3-joblib): Open3D runs single-process")
    return ok


def prepare_dataset(work):
    ds = os.path.join(work, "dataset")
    os.makedirs(ds, exist_ok=True)
    for sub in ("image", "depth"):
        link = os.path.join(ds, sub)
        if not os.path.islink(link):
            os.symlink(os.path.join(os.path.abspath(DATASET), sub), link)
    cfg = dict(name="icl-nuim-livingroom1-clean", path_dataset=ds, path_intrinsic="", depth_max=3.0,
               voxel_size=0.05, depth_diff_max=0.07, preference_loop_closure_odometry=0.1,
               preference_loop_closure_registration=5.0, tsdf_cubic_size=3.0, icp_method="color",
               global_registration="ransac", python_multi_threading=has_joblib())
    path = os.path.join(work, "config.json")
    json.dump(cfg, open(path, "w"), indent=2)
    return ds, path


def run_open3d(work, reuse):
    times_path = os.path.join(work, "open3d_times.json")
    ds, cfg = prepare_dataset(work)
    traj = os.path.join(ds, "scene", "trajectory.log")
    if reuse and os.path.exists(times_path) and os.path.exists(traj):
        return json.load(open(times_path)), traj
    env = dict(os.environ, OMP_NUM_THREADS="2", OMP_WAIT_POLICY="passive")
    times = {}
    for flag, name in STAGES:
        t0 = time.time()
        with open(os.path.join(work, f"open3d_{flag}.log"), "w") as log:
            subprocess.run(["nice", "-n", "10", "/usr/bin/python3", O3D_SYSTEM, "--config", cfg, f"--{flag}"],
                           env=env, stdout=log, stderr=subprocess.STDOUT, check=True,
                           cwd=os.path.dirname(O3D_SYSTEM))
        times[name] = time.time() - t0
        print(f"open3d {name}: {times[name]:.1f} s", flush=True)
        json.dump(times, open(times_path, "w"), indent=2)
    return times, traj


LOG_LINES = {"make": "- Making fragments", "register": "- Register fragments", "refine": "- Refine registration",
             "integrate": "- Integrate frames"}


def open3d_inner_times(work):
    """Stage times run_system.py prints itself (no interpreter start / imports), {name: s}."""
    out = {}
    for flag, name in STAGES:
        path = os.path.join(work, f"open3d_{flag}.log")
        if not os.path.exists(path):
            continue
        for line in open(path):
            if line.startswith(LOG_LINES[flag]):
                h, m, sec = line.split()[-1].split(":")
                out[name] = 3600 * int(h) + 60 * int(m) + float(sec)
    return out


def stage_times_from_report(report):
    """Per-stage seconds from objscan's hifi report.json ("seconds": fragments,
    registration, refinement, integration, total), named as Open3D's stages."""
    names = {"fragments": "fragments", "registration": "register", "refinement": "refine",
             "integration": "integrate", "total": "total"}
    seconds = report.get("seconds", {})
    return {names[k]: float(v) for k, v in seconds.items() if k in names}


def run_objscan(binary, work):
    help_text = subprocess.run([binary, "reconstruct", "--help"], capture_output=True, text=True).stdout
    if "--pipeline" not in help_text:
        print(f"objscan: {binary} reconstruct does not accept --pipeline yet: skipped")
        return None, None
    out = os.path.join(work, "objscan_hifi")
    t0 = time.time()
    proc = subprocess.run([binary, "reconstruct", DATASET, "--pipeline", "hifi", "-o", out, "--json", "--no-resume"],
                          capture_output=True, text=True)
    wall = time.time() - t0
    if proc.returncode != 0:
        print(f"objscan failed ({proc.returncode}):\n{proc.stderr[-2000:]}")
        return None, None
    try:
        report = json.loads(proc.stdout)
    except json.JSONDecodeError:
        report = {}
    times = stage_times_from_report(report)
    times["total"] = wall
    traj = os.path.join(out, "trajectory.log")
    return times, traj if os.path.exists(traj) else None


def run_scene_bench(binary, work):
    """bench_scene's BM_Open3d on the fragments of the Open3D run: {counter: value} or None."""
    if not binary or not os.path.exists(binary):
        print(f"bench_scene: {binary} absent: skipped")
        return None
    env = dict(os.environ, OBJSCAN_SCENE_BENCH_DIR=os.path.join(work, "dataset"))
    proc = subprocess.run([binary, "--benchmark_filter=Open3d", "--benchmark_format=json"], env=env,
                          capture_output=True, text=True)
    try:
        bench = json.loads(proc.stdout)["benchmarks"][0]
    except (json.JSONDecodeError, KeyError, IndexError):
        print(f"bench_scene failed ({proc.returncode}): {proc.stderr[-1000:]}")
        return None
    if bench.get("error_occurred"):
        print(f"bench_scene: {bench.get('error_message')}")
        return None
    return bench


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--objscan", default=os.path.join(HERE, "..", "build", "apps", "objscan", "objscan"))
    ap.add_argument("--bench-scene", default=os.path.join(HERE, "..", "build", "bench", "bench_scene"))
    ap.add_argument("--work", default="/tmp/o3d_recon")
    ap.add_argument("--reuse", action="store_true", help="reuse the Open3D run found in --work")
    ap.add_argument("--skip-open3d", action="store_true")
    ap.add_argument("--skip-objscan", action="store_true")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    o3d_times, o3d_traj = ({}, None) if a.skip_open3d else run_open3d(a.work, a.reuse)
    if o3d_times:
        o3d_times["total"] = sum(v for k, v in o3d_times.items() if k != "total")
    obj_times, obj_traj = (None, None) if a.skip_objscan else run_objscan(a.objscan, a.work)
    obj_times = obj_times or {}

    print(f"\n{'stage':<12}{'Open3D s':>12}{'objscan s':>12}{'ratio':>10}")
    names = [n for _, n in STAGES] + sorted(set(obj_times) - {n for _, n in STAGES} - {"total"}) + ["total"]
    for n in names:
        o, b = o3d_times.get(n), obj_times.get(n)
        fmt = lambda v: f"{v:12.1f}" if v is not None else f"{'-':>12}"
        ratio = f"{o / b:10.1f}" if o and b else f"{'-':>10}"
        print(f"{n:<12}{fmt(o)}{fmt(b)}{ratio}")

    scene = None if a.skip_open3d else run_scene_bench(a.bench_scene, a.work)
    if scene:
        reg = scene["reg_prep_s"] + scene["reg_pairs_s"] + scene["reg_opt_s"]
        ref = scene["ref_prep_s"] + scene["ref_pairs_s"] + scene["ref_opt_s"]
        print(f"\nStages 2-4 on Open3D's {int(scene['fragments'])} fragments ({int(scene['points'])} points), "
              "objscan's layer scene in-process, without PLY reads; Open3D's as run_system.py prints them, with its PLY reads)")
        print(f"{'stage':<12}{'Open3D s':>12}{'objscan s':>12}{'ratio':>10}")
        inner = open3d_inner_times(a.work)
        for name, mine in (("register", reg), ("refine", ref)):
            o = inner.get(name, o3d_times.get(name))
            print(f"{name:<12}{o:12.1f}{mine:12.2f}{o / mine:10.1f}" if o else f"{name:<12}{'-':>12}{mine:12.2f}")
        print(f"  loop closures kept {int(scene['loops_kept'])}, pruned {int(scene['pruned'])}; final fragment poses vs "
              f"Open3D's: {scene['vs_o3d4_deg']:.3f} deg, {scene['vs_o3d4_cm']:.2f} cm (after stage 3: "
              f"{scene['vs_o3d3_deg']:.3f} deg, {scene['vs_o3d3_cm']:.2f} cm)")

    ref = read_log(os.path.join(DATASET, "test_scene", "trajectory.log"))
    trajs = {"open3d": o3d_traj, "objscan": obj_traj}
    print(f"\nATE RMSE after rigid alignment (cm), reference = test_scene/trajectory.log ({len(ref)} poses)")
    for name, path in trajs.items():
        if path:
            print(f"  {name:<8} vs reference: {100 * ate_rmse(ref, read_log(path)):.2f}")
    if o3d_traj and obj_traj:
        print(f"  objscan vs open3d   : {100 * ate_rmse(read_log(o3d_traj), read_log(obj_traj)):.2f}")


if __name__ == "__main__":
    sys.exit(main())
