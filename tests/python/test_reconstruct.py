"""reconstruct(): the CLI's pipeline with the CLI's options (same names,
defaults, checks, results), a progress callback, the report as a dict, the
mesh and trajectory as arrays; the GIL released; Ctrl-C stops it."""
import json
import os
import pathlib
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import objscan
from conftest import cli_error, run_cli


def test_fast_pipeline_matches_the_cli(synth_scan, tmp_path):
    calls = []
    r = objscan.reconstruct(synth_scan, tmp_path / "py", voxel=0.01,
                            progress=lambda stage, done, total: calls.append((stage, done, total)))
    assert r.status == "success" and r.report["status"] == "success"
    assert r.report == json.loads((tmp_path / "py" / "report.json").read_text())
    assert calls[-1] == ("frames", 30, 30) and len(calls) == 30
    assert r.mesh.vertices.shape[1] == 3 and r.mesh.triangles.shape[0] > 500 and r.mesh.colors.dtype == np.uint8
    assert r.mesh.triangles.max() < len(r.mesh.vertices)
    assert len(r.trajectory) == 30 and r.trajectory.poses.shape == (30, 4, 4)
    # The CLI with the same flags gives the same trajectory and options.
    run_cli("reconstruct", synth_scan, "--voxel", 0.01, "-o", tmp_path / "cli")
    cli = json.loads((tmp_path / "cli" / "report.json").read_text())
    assert cli["options"] == r.report["options"]
    assert (tmp_path / "cli" / "trajectory.txt").read_text() == (tmp_path / "py" / "trajectory.txt").read_text()
    # Against the synthetic ground truth.
    ate = objscan.eval_traj(synth_scan.with_suffix(".gt.log"), r.trajectory)["ate_m"]["rmse"]
    assert ate < 0.01


def test_defaults_are_the_clis(synth_scan, tmp_path):
    # No options: the same options in both reports, and the same outcome
    # (whichever it is: 8 frames of this scan at the default voxel may not track).
    r = objscan.reconstruct(synth_scan, tmp_path / "py", max_frames=8, no_mesh=True)
    code, _, _ = run_cli("reconstruct", synth_scan, "--max-frames", 8, "--no-mesh", "-o", tmp_path / "cli", check=False)
    cli = json.loads((tmp_path / "cli" / "report.json").read_text())
    assert cli["options"] == r.report["options"]
    assert cli["status"] == r.status and code == (0 if r.status != "lost" else 3)
    assert r.mesh is None and r.output == str(tmp_path / "py")


def test_temporary_output_and_a_scan_object(synth_scan):
    scan = objscan.open_scan(synth_scan, stride=3)
    r = objscan.reconstruct(scan, voxel=0.01, lambda_=0.5)
    assert r.output is None and r.report["frames"]["read"] == 10 and len(r.mesh.vertices) > 0
    assert r.report["options"]["odometry"]["lambda_rgbd"] == 0.5
    assert len(list(scan)) == 10  # the scan is still usable


def test_option_errors_are_the_clis(synth_scan, tmp_path):
    with pytest.raises(objscan.InvalidArgument) as e:
        objscan.reconstruct(synth_scan, tmp_path / "x", voxel=-1)
    assert isinstance(e.value, ValueError) and "voxel_size_m" in str(e.value)
    assert str(e.value) == cli_error("reconstruct", synth_scan, "--voxel", -1, "-o", tmp_path / "x")
    with pytest.raises(ValueError, match='pipeline must be fast or hifi \\(got "slow"\\)'):
        objscan.reconstruct(synth_scan, tmp_path / "x", pipeline="slow")
    with pytest.raises(ValueError, match="fps must be >= 0"):
        objscan.reconstruct(synth_scan, tmp_path / "x", fps=-1)
    with pytest.raises(TypeError, match="voxel takes a number"):
        objscan.reconstruct(synth_scan, tmp_path / "x", voxel="fine")
    with pytest.raises(TypeError, match="unexpected keyword argument 'voxels'"):
        objscan.reconstruct(synth_scan, tmp_path / "x", voxels=0.01)
    with pytest.raises(objscan.IoError):
        objscan.reconstruct(tmp_path / "missing.zip", tmp_path / "x")
    assert not (tmp_path / "x" / "mesh.ply").exists()


def test_hifi(synth_scan, tmp_path):
    r = objscan.reconstruct(synth_scan, tmp_path / "hifi", pipeline="hifi", fragment_frames=15, voxel=0.01)
    assert r.status == "success" and len(r.report["fragments"]) >= 2
    assert len(r.trajectory) == 30 and len(r.mesh.triangles) > 500
    cloud = objscan.read_point_cloud(tmp_path / "hifi" / "fragments" / "fragment_000.ply")
    assert len(cloud) > 100 and cloud.points.dtype == np.float32


def test_releases_the_gil(synth_scan):
    ticks = [0]
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks[0] += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    start = time.time()
    objscan.reconstruct(synth_scan, voxel=0.01, no_mesh=True)
    elapsed = time.time() - start
    stop.set()
    t.join()
    # With the GIL held, the thread could tick only around the 30 progress
    # callbacks; released, it ticks every millisecond or so all along.
    assert ticks[0] > 150, (ticks[0], elapsed)


def test_ctrl_c_interrupts(synth_scan, tmp_path):
    # Ctrl-C (SIGINT from another thread, as a terminal sends it) while the
    # pipeline runs: KeyboardInterrupt within a frame or two, no outputs.
    out = tmp_path / "interrupted"
    script = f"""
import os, signal, sys, threading
import objscan
frames = []
def progress(stage, done, total):
    frames.append(done)
    if done == 3:
        threading.Timer(0.05, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
try:
    objscan.reconstruct({str(synth_scan)!r}, {str(out)!r}, voxel=0.01, progress=progress)
except KeyboardInterrupt:
    print("interrupted after", frames[-1])
    sys.exit(7)
print("not interrupted")
"""
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120,
                       env=dict(os.environ))
    assert r.returncode == 7, r.stdout + r.stderr
    assert int(r.stdout.split()[-1]) < 30
    assert not (out / "mesh.ply").exists() and not (out / "report.json").exists()


def test_ctrl_c_interrupts_without_a_callback(synth_scan, tmp_path):
    # No Python code runs while the pipeline does: only the module's own
    # checks (PyErr_CheckSignals in the command's callbacks) can stop it
    # before it ends and writes report.json.
    out = tmp_path / "interrupted"
    script = f"""
import os, signal, sys, threading, time
import objscan
threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
start = time.time()
try:
    objscan.reconstruct({str(synth_scan)!r}, {str(out)!r}, voxel=0.01, pipeline="hifi", fragment_frames=10)
except KeyboardInterrupt:
    print("interrupted after", time.time() - start)
    sys.exit(7)
"""
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300,
                       env=dict(os.environ))
    assert r.returncode == 7, r.stdout + r.stderr
    assert not (out / "report.json").exists() and not (out / "mesh.ply").exists(), r.stdout


def test_integrate_matches_the_cli(synth_scan, tmp_path):
    i = objscan.integrate(synth_scan, tmp_path / "py.ply", voxel=0.01)
    assert i.report["frames"]["integrated"] == 30 and i.output == str(tmp_path / "py.ply")
    run_cli("integrate", synth_scan, "--voxel", 0.01, "-o", tmp_path / "cli.ply")
    cli = json.loads((tmp_path / "cli.report.json").read_text())
    assert cli["options"] == i.report["options"] and cli["mesh"]["vertices"] == len(i.mesh.vertices)
    mesh = objscan.read_mesh(tmp_path / "py.ply")
    np.testing.assert_array_equal(mesh.vertices, i.mesh.vertices)
    np.testing.assert_array_equal(mesh.triangles, i.mesh.triangles)
    # A scan without poses and no poses given: the CLI's message.
    no_poses = pathlib.Path(os.environ["OBJSCAN_SOURCE_DIR"]) / "tests" / "data" / "io" / "redwood_tiny.zip"
    with pytest.raises(objscan.InvalidArgument, match="carries no poses") as e:
        objscan.integrate(no_poses, tmp_path / "none.ply")
    assert str(e.value) == cli_error("integrate", no_poses, "-o", tmp_path / "none.ply")
