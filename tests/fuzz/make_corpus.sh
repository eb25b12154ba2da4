#!/bin/bash
# Writes the fuzzers' seed corpora (tests/fuzz/<target>/) from the project's
# own test fixtures and small files made here; run from anywhere. Files a
# fuzzer found (regressions) are kept: this only adds and replaces seeds.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
data=$here/../data
seed() {  # TARGET NAME: stdin to tests/fuzz/TARGET/NAME
  mkdir -p "$here/$1"
  cat >"$here/$1/$2"
}
for f in "$data"/io/png_variants/*.png "$data"/io/sevenscenes_tiny/frame-000000.*.png "$data"/io/bad/*.png; do
  seed png "$(basename "$f")" <"$f"
done
# JPEG: the colour of a ScanNet fixture frame (baseline, 16x12) and a truncated copy.
/usr/bin/python3 - "$data/recordings/make_recordings.py" "$here/jpeg" <<'PY'
import importlib.util, os, sys
spec = importlib.util.spec_from_file_location("mr", sys.argv[1]); mr = importlib.util.module_from_spec(spec)
spec.loader.exec_module(mr)
os.makedirs(sys.argv[2], exist_ok=True)
jpg = mr.jpeg_grey(16, 16, lambda bx, by: mr.grey_level(bx, by, 0))
open(os.path.join(sys.argv[2], "grey16.jpg"), "wb").write(jpg)
open(os.path.join(sys.argv[2], "truncated.jpg"), "wb").write(jpg[: len(jpg) // 2])
PY
for f in "$data"/io/redwood_tiny.zip "$data"/io/redwood_prefixed.zip "$data"/io/bad/truncated.zip "$data"/io/bad/not_a_scan.zip; do
  seed redwood_zip "$(basename "$f")" <"$f"
done
for f in "$data"/recordings/*.bag; do seed bag "$(basename "$f")" <"$f"; done
for f in "$data"/recordings/*.klg; do seed klg "$(basename "$f")" <"$f"; done
for f in "$data"/recordings/*.sens; do seed sens "$(basename "$f")" <"$f"; done
seed trajectory open3d.log <"$data/io/open3d_tiny/trajectory.log"
seed trajectory tum.txt <"$data/io/tum_tiny/groundtruth.txt"
seed trajectory pose.txt <"$data/io/sevenscenes_tiny/frame-000000.pose.txt"
seed intrinsics open3d.json <"$data/io/open3d_tiny/camera_intrinsic.json"
seed intrinsics redwood.json <"$data/io/redwood_tiny.intrinsic.json"
seed intrinsics k.txt <"$data/io/sevenscenes_tiny/camera-intrinsics.txt"
seed intrinsics negative_focal.json <"$data/io/bad/negative_focal.json"
seed intrinsics malformed.txt <"$data/io/bad/malformed_intrinsics.txt"
# PLY: a tetrahedron, ascii with normals and colours, and binary little-endian.
seed ply ascii.ply <<'PLY'
ply
format ascii 1.0
element vertex 4
property float x
property float y
property float z
property float nx
property float ny
property float nz
property uchar red
property uchar green
property uchar blue
element face 4
property list uchar int vertex_indices
end_header
0 0 0 0 0 -1 255 0 0
1 0 0 0 0 -1 0 255 0
0 1 0 0 0 -1 0 0 255
0 0 1 1 1 1 255 255 255
3 0 2 1
3 0 1 3
3 0 3 2
4 1 2 3 0
PLY
/usr/bin/python3 - "$here/ply/binary.ply" <<'PY'
import struct, sys
v = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
f = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
head = ("ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
        "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face 4\n"
        "property list uchar int vertex_indices\nend_header\n").encode()
body = b"".join(struct.pack("<3f3B", *p, 200, 100, 50) for p in v) + b"".join(struct.pack("<B3i", 3, *t) for t in f)
open(sys.argv[1], "wb").write(head + body)
PY
seed pose_graph tiny.g2o <<'G2O'
VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1
VERTEX_SE3:QUAT 1 1 0 0 0 0 0 1
EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 100 0 0 0 0 0 100 0 0 0 0 100 0 0 0 400 0 0 400 0 400
G2O
seed pose_graph graph.json <<'JSON'
{"format": "objscan-pose-graph", "version": 1,
 "nodes": [{"world_from_node": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}, {"world_from_node": [1, 0, 0, 0.1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}],
 "edges": [{"i": 0, "j": 1, "uncertain": true, "confidence": 0.5, "i_from_j": [1, 0, 0, 0.1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1],
            "information": [100, 0, 0, 0, 0, 0, 0, 100, 0, 0, 0, 0, 0, 0, 100, 0, 0, 0, 0, 0, 0, 100, 0, 0, 0, 0, 0, 0, 100, 0, 0, 0, 0, 0, 0, 100]}]}
JSON
seed pose_graph open3d.json <<'JSON'
{"class_name": "PoseGraph", "version_major": 1, "version_minor": 0,
 "nodes": [{"class_name": "PoseGraphNode", "pose": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}, {"class_name": "PoseGraphNode", "pose": [1, 0, 0, 0.1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}],
 "edges": [{"class_name": "PoseGraphEdge", "source_node_id": 1, "target_node_id": 0, "uncertain": false,
            "confidence": 1.0, "transformation": [1, 0, 0, 0.1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], "information": [100, 0, 0, 0, 0, 0, 0, 100, 0, 0, 0, 0, 0, 0, 100, 0, 0, 0, 0, 0, 0, 100, 0, 0, 0, 0, 0, 0, 100, 0, 0, 0, 0, 0, 0, 100]}]}
JSON
printf '\000["00001", "00002", "00003"]' | seed catalog rgbds
printf '\001{"chair": ["00001", "00002"], "mug": ["00003"]}' | seed catalog categories
printf '\002["00002"]' | seed catalog meshes
echo "seed corpora in $here"
