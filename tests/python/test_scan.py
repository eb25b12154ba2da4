"""open_scan: frames as NumPy views, intrinsics, ground truth, info() as the
CLI's, options with the CLI's names and checks, errors with its messages."""
import numpy as np
import pytest

import objscan
from conftest import cli_error, cli_json


def depth_raw(x, y, k):  # tests/data/io/make_fixtures.py
    return 0 if x == 0 and y == 0 else 1000 + 10 * x + 100 * y + k


def test_frames_are_numpy_views_with_known_values(io_data):
    scan = objscan.open_scan(io_data / "sevenscenes_tiny")
    assert len(scan) == 3
    assert scan.format == "7scenes"
    assert scan.intrinsics == {"fx": 14.0, "fy": 14.0, "cx": 7.5, "cy": 5.5, "width": 16, "height": 12}
    frames = list(scan)
    assert [f.index for f in frames] == [0, 1, 3]  # the scan's own numbers (frame 2 is missing)
    for f in frames:
        assert f.depth.dtype == np.float32 and f.depth.shape == (12, 16)
        assert f.color.dtype == np.uint8 and f.color.shape == (12, 16, 3)
        k = f.index
        expected = np.array([[depth_raw(x, y, k) / 1000.0 for x in range(16)] for y in range(12)], np.float32)
        expected[0, 1] = 0  # 65535: invalid in 7-Scenes
        np.testing.assert_allclose(f.depth, expected, atol=1e-6)
        assert tuple(f.color[5, 3]) == (16 * 3, 20 * 5, 40 * k)
        assert f.ground_truth.shape == (4, 4)
    # No copy: two reads of a property view the same buffer, owned by the frame.
    f = frames[0]
    a, b = f.depth, f.depth
    assert np.shares_memory(a, b) and a.base is not None
    a[2, 2] = 42.0
    assert b[2, 2] == 42.0
    del f, frames
    assert a[2, 2] == 42.0  # the view keeps the frame alive


def test_indexing_and_iteration_agree(io_data):
    scan = objscan.open_scan(io_data / "sevenscenes_tiny")
    assert scan[-1].index == 3 and scan[0].index == 0 and scan[1].index == 1
    np.testing.assert_array_equal(scan[2].depth, list(scan)[2].depth)
    with pytest.raises(IndexError):
        scan[3]


def test_selection_options_are_the_clis(io_data):
    scan = objscan.open_scan(io_data / "sevenscenes_tiny", stride=2)
    assert [f.index for f in scan] == [0, 3]
    scan = objscan.open_scan(io_data / "sevenscenes_tiny", first=1, last=3)
    assert [f.index for f in scan] == [1, 3]
    scan = objscan.open_scan(io_data / "tum_tiny", camera="14,15,7.5,5.5", depth_scale=1000)
    assert scan.intrinsics["fy"] == 15.0 and scan.depth_scale == 1000.0


def test_info_is_the_clis(io_data):
    path = io_data / "sevenscenes_tiny"
    assert objscan.open_scan(path).info() == cli_json("info", "--json", path)
    assert objscan.open_scan(path, stride=2).info() == cli_json("info", "--json", "--stride", 2, path)


def test_errors_are_the_clis(io_data, tmp_path):
    missing = tmp_path / "no-such-scan.zip"
    with pytest.raises(objscan.IoError) as e:
        objscan.open_scan(missing)
    assert isinstance(e.value, OSError) and isinstance(e.value, objscan.Error)
    assert str(e.value) == cli_error("info", missing)
    with pytest.raises(objscan.InvalidArgument) as e:
        objscan.open_scan(io_data / "sevenscenes_tiny", stride=0)
    assert isinstance(e.value, ValueError)
    assert str(e.value) == cli_error("info", "--stride", 0, io_data / "sevenscenes_tiny")
    with pytest.raises(objscan.FormatError) as e:
        objscan.open_scan(io_data / "bad" / "not_a_scan")
    assert "folder holds no scan" in str(e.value)
    with pytest.raises(TypeError, match="unexpected keyword argument 'strid'"):
        objscan.open_scan(io_data / "sevenscenes_tiny", strid=2)
    with pytest.raises(TypeError, match="stride takes an integer"):
        objscan.open_scan(io_data / "sevenscenes_tiny", stride="2")
    with pytest.raises(ValueError, match="unknown scan format"):
        objscan.open_scan(io_data / "sevenscenes_tiny", format="nope")


def test_docstrings():
    for f in (objscan.open_scan, objscan.reconstruct, objscan.integrate, objscan.eval_traj, objscan.eval_mesh,
              objscan.read_mesh, objscan.read_point_cloud, objscan.read_trajectory):
        assert f.__doc__ and len(f.__doc__) > 40, f
    for cls in (objscan.Scan, objscan.Frame, objscan.Mesh, objscan.PointCloud, objscan.Trajectory,
                objscan.Reconstruction, objscan.Integration):
        assert cls.__doc__, cls
    assert "depth_max (float = 3)" in objscan.reconstruct.__doc__  # defaults come from the option table
    assert "stride (int = 1)" in objscan.open_scan.__doc__
