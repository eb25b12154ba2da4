"""eval_traj / eval_mesh: the CLI's JSON as dicts, its options and errors;
meshes as arrays, PLY round trips, to_open3d where Open3D is installed."""
import json

import numpy as np
import pytest

import objscan
from conftest import cli_error, cli_json, run_cli


@pytest.fixture(scope="module")
def mesh_file(synth_scan, tmp_path_factory):
    out = tmp_path_factory.mktemp("mesh") / "mesh.ply"
    objscan.integrate(synth_scan, out, voxel=0.01)
    return out


def test_eval_traj_is_the_clis(synth_scan, tmp_path):
    est = tmp_path / "est"
    r = objscan.reconstruct(synth_scan, est, voxel=0.01, no_mesh=True)
    gt = synth_scan.with_suffix(".gt.log")
    py = objscan.eval_traj(gt, est / "trajectory.txt", align="se3", delta=5, delta_unit="frames")
    cli = cli_json("eval", "traj", "--gt", gt, "--est", est / "trajectory.txt", "--align", "se3", "--delta", 5,
                   "--delta-unit", "frames", "--json")
    assert py == cli
    assert objscan.eval_traj(gt, r.trajectory)["matched"] == 30
    with pytest.raises(ValueError, match="associate must be auto, timestamp or index"):
        objscan.eval_traj(gt, r.trajectory, associate="nearest")
    with pytest.raises(objscan.IoError) as e:
        objscan.eval_traj(tmp_path / "none.txt", r.trajectory)
    assert str(e.value) == cli_error("eval", "traj", "--gt", tmp_path / "none.txt", "--est", est / "trajectory.txt")


def test_eval_mesh_is_the_clis(mesh_file):
    py = objscan.eval_mesh(mesh_file, mesh_file, samples=20000, threshold=0.005)
    assert py == cli_json("eval", "mesh", "--ref", mesh_file, "--est", mesh_file, "--samples", 20000,
                          "--threshold", 0.005, "--json")
    assert py["accuracy_m"]["mean"] == 0 and py["fscore"] == 1.0
    synth = objscan.eval_mesh("synth:tabletop", mesh_file, samples=20000)
    assert synth["accuracy_m"]["median"] < 0.01 and synth["crop_radius_m"] > 0  # the scene's own region
    with pytest.raises(TypeError, match="crop_center takes a sequence"):
        objscan.eval_mesh(mesh_file, mesh_file, crop_center=1.0)
    with pytest.raises(ValueError, match="crop_center takes 3 numbers"):
        objscan.eval_mesh(mesh_file, mesh_file, crop_center=(1.0, 2.0))


def test_mesh_arrays_and_files(mesh_file, tmp_path):
    mesh = objscan.read_mesh(mesh_file)
    v = mesh.vertices
    assert v.dtype == np.float32 and v.shape == (len(mesh), 3) and np.shares_memory(v, mesh.vertices)
    assert mesh.triangles.dtype == np.int32 and mesh.colors.shape == v.shape
    mesh.write(tmp_path / "copy.ply")
    copy = objscan.read_mesh(tmp_path / "copy.ply")
    np.testing.assert_array_equal(copy.vertices, v)
    np.testing.assert_array_equal(copy.colors, mesh.colors)
    cloud = objscan.read_point_cloud(mesh_file)
    np.testing.assert_array_equal(cloud.points, v)
    with pytest.raises(objscan.FormatError):
        objscan.read_mesh(__file__)


def test_to_open3d(mesh_file):
    o3d = pytest.importorskip("open3d")
    mesh = objscan.read_mesh(mesh_file)
    m = mesh.to_open3d()
    assert isinstance(m, o3d.geometry.TriangleMesh)
    np.testing.assert_allclose(np.asarray(m.vertices), mesh.vertices, atol=1e-6)
    np.testing.assert_array_equal(np.asarray(m.triangles), mesh.triangles)
    np.testing.assert_allclose(np.asarray(m.vertex_colors) * 255, mesh.colors, atol=1e-3)
    c = objscan.read_point_cloud(mesh_file).to_open3d()
    assert len(c.points) == len(mesh)
