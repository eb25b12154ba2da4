"""7-Scenes frames for the Open3D peer scripts (open3d_tsdf.py, open3d_odometry.py).

Import after setting OMP_* (it imports open3d)."""
import glob
import os

import numpy as np
import open3d as o3d


def read_frames(folder, n=None):
    """(stem, depth uint16 mm with 65535 -> 0, colour) of the first n frames (all if n is None),
    in folder or below it (3DMatch keeps them in seq-XX/); colour .color.jpg (7-Scenes) or
    .color.png (3DMatch)."""
    pattern = os.path.join(folder, "**", "frame-*.depth.png")
    for depth_path in sorted(glob.glob(pattern, recursive=True))[:n]:
        stem = depth_path[: -len(".depth.png")]
        depth = np.asarray(o3d.io.read_image(depth_path)).astype(np.uint16)
        depth[depth == 65535] = 0
        yield stem, depth, np.asarray(o3d.io.read_image(glob.glob(stem + ".color.*")[0]))
