"""The recording formats through the module: RealSense .bag, ElasticFusion
.klg, ScanNet .sens (whose poses are the scan's ground truth)."""
import numpy as np
import pytest

import objscan
from conftest import run_cli


@pytest.mark.parametrize("name", ["realsense_none.bag", "realsense_bz2.bag", "realsense_lz4.bag"])
def test_realsense_bags(recordings, name):
    scan = objscan.open_scan(recordings / name)
    assert scan.format == "realsense-bag" and len(scan) == 3 and not scan.color_registered
    for k, f in enumerate(scan):
        assert f.depth[11, 15] == pytest.approx((1000 + 150 + 1100 + k) / 1000.0)
        assert tuple(f.color[11, 15]) == (240, 220, 40 * k)


def test_klg_with_intrinsics(recordings):
    with pytest.warns(RuntimeWarning, match="frame 3 has depth but no colour"):
        frames = list(objscan.open_scan(recordings / "elasticfusion.klg", camera="20,20,7.5,7.5"))
    assert [f.index for f in frames] == [0, 1, 2]
    assert frames[1].color.shape == (16, 16, 3) and frames[1].color[9, 9, 0] == 40 + 30 + 50 + 10


def test_sens_ground_truth_evaluates_to_zero(recordings, tmp_path):
    sens = recordings / "scannet.sens"
    scan = objscan.open_scan(sens)
    assert scan.has_ground_truth and len(scan) == 3
    assert scan[1].ground_truth is None  # -inf in the file: unknown
    gt = objscan.read_trajectory(sens)
    assert list(gt.indices) == [0, 2]
    np.testing.assert_allclose(gt.poses[1][:3, 3], [0.2, 0.0, 0.5], atol=1e-6)
    # The scan's own poses as an estimate: zero error, in the module and in the CLI.
    est = tmp_path / "est.txt"
    gt.write(est)
    # (Two poses: too few to align, so compared as they are.)
    opts = dict(align="none", delta=1, delta_unit="frames")
    assert objscan.eval_traj(sens, est, **opts)["ate_m"]["rmse"] == pytest.approx(0, abs=1e-6)
    assert objscan.eval_traj(scan, gt, **opts)["ate_m"]["rmse"] == pytest.approx(0, abs=1e-6)
    out = run_cli("eval", "traj", "--gt", sens, "--est", est, "--align", "none", "--delta", 1, "--delta-unit",
                  "frames")[1]
    assert "ATE" in out


def test_recording_errors(recordings):
    with pytest.raises(objscan.FormatError, match="no colour stream"):
        objscan.open_scan(recordings / "realsense_depth_only.bag")
