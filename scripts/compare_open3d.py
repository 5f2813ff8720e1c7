#!/usr/bin/env python3
"""Side-by-side alignment comparison: warpgrasp's surflet-pair pose clustering against Open3D's
FPFH + RANSAC global registration followed by point-to-plane ICP, on the same pairs of the
default dataset: rigid copies (instance 00 of each category under a random motion) and category
pairs (instances 00/01 and 01/02). Each tool samples its own points from the same meshes
(warpgrasp at its default density, Open3D 8000 points, 5 mm voxels).

Errors, in mm:
- rigid copies: the mean distance between A(p) and T(p) over the source vertices, for the
  estimated A and the true motion T (symmetric objects may legitimately differ);
- category pairs: the mean distance between A(p) and p's ground-truth correspondent on the
  target (the target vertex with the nearest canonical position cx, cy, cz of the same part).

Run from the repository root after building: python3 scripts/compare_open3d.py
Needs: pip install open3d-cpu numpy scipy (Open3D also needs Debian's libusb-1.0-0).
"""
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import open3d as o3d
from scipy.spatial import cKDTree

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "datasets", "default")
BIN = os.path.join(ROOT, "target", "release", "warpgrasp")
CATEGORIES = ["spray_bottle", "joystick", "shovel_handle", "drill", "mug", "bottle", "hammer"]


def read_ply(path):
    """Vertices, faces and vertex properties of a binary little-endian PLY (warpgrasp's layout)."""
    with open(path, "rb") as f:
        header = []
        while True:
            line = f.readline().decode().strip()
            header.append(line)
            if line == "end_header":
                break
        props, counts, element = [], {}, None
        for line in header:
            words = line.split()
            if words[0] == "element":
                element = words[1]
                counts[element] = int(words[2])
            elif words[0] == "property" and element == "vertex":
                props.append((words[2], "u1" if words[1] == "uchar" else "<f4"))
        vertices = np.frombuffer(f.read(counts["vertex"] * sum(np.dtype(t).itemsize for _, t in props)), dtype=np.dtype(props))
        faces = np.frombuffer(f.read(counts["face"] * 13), dtype=np.dtype([("n", "u1"), ("i", "<i4", 3)]))["i"]
    return vertices, faces


def write_ply(path, points, faces):
    with open(path, "w") as f:
        f.write(f"ply\nformat ascii 1.0\nelement vertex {len(points)}\nproperty float x\nproperty float y\nproperty float z\n")
        f.write(f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n")
        np.savetxt(f, points, fmt="%.7f")
        np.savetxt(f, np.hstack([np.full((len(faces), 1), 3), faces]), fmt="%d")


def random_motion(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    m = np.eye(4)
    m[:3, :3], m[:3, 3] = r, rng.uniform(-0.3, 0.3, 3)
    return m


def warpgrasp(source, target):
    start = time.perf_counter()
    out = subprocess.run([BIN, "align", source, target, "--json"], check=True, capture_output=True, text=True)
    elapsed = time.perf_counter() - start
    return np.array(json.loads(out.stdout)["matrix"]), elapsed


def open3d(source, target, voxel=0.005):
    start = time.perf_counter()
    clouds = []
    for path in (source, target):
        mesh = o3d.io.read_triangle_mesh(path)
        mesh.compute_vertex_normals()
        pcd = mesh.sample_points_uniformly(8000, use_triangle_normal=True)
        down = pcd.voxel_down_sample(voxel)
        down.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=2 * voxel, max_nn=30))
        fpfh = o3d.pipelines.registration.compute_fpfh_feature(down, o3d.geometry.KDTreeSearchParamHybrid(radius=5 * voxel, max_nn=100))
        clouds.append((down, fpfh))
    (s, sf), (t, tf) = clouds
    reg = o3d.pipelines.registration
    result = reg.registration_ransac_based_on_feature_matching(
        s, t, sf, tf, True, 1.5 * voxel, reg.TransformationEstimationPointToPoint(False), 3,
        [reg.CorrespondenceCheckerBasedOnEdgeLength(0.9), reg.CorrespondenceCheckerBasedOnDistance(1.5 * voxel)],
        reg.RANSACConvergenceCriteria(100000, 0.999))
    icp = reg.registration_icp(s, t, voxel, result.transformation, reg.TransformationEstimationPointToPlane())
    return icp.transformation, time.perf_counter() - start


def apply(m, p):
    return p @ m[:3, :3].T + m[:3, 3]


def main():
    if not os.path.exists(BIN):
        sys.exit("build first: cargo build --release")
    o3d.utility.random.seed(1)
    rng = np.random.default_rng(7)
    rows = {"rigid": {"warpgrasp": [], "open3d": []}, "category": {"warpgrasp": [], "open3d": []}}
    with tempfile.TemporaryDirectory() as tmp:
        for c in CATEGORIES:
            v, f = read_ply(os.path.join(DATA, f"{c}_00.ply"))
            p = np.stack([v["x"], v["y"], v["z"]], axis=1).astype(float)
            truth = random_motion(rng)
            src, dst = os.path.join(tmp, f"{c}_a.ply"), os.path.join(tmp, f"{c}_b.ply")
            write_ply(src, p, f)
            write_ply(dst, apply(truth, p), f)
            for name, tool in (("warpgrasp", warpgrasp), ("open3d", open3d)):
                m, seconds = tool(src, dst)
                error = np.linalg.norm(apply(m, p) - apply(truth, p), axis=1).mean()
                rows["rigid"][name].append((seconds, error))
        for c in CATEGORIES:
            for a, b in ((0, 1), (1, 2)):
                src, dst = os.path.join(DATA, f"{c}_{a:02}.ply"), os.path.join(DATA, f"{c}_{b:02}.ply")
                va, _ = read_ply(src)
                vb, _ = read_ply(dst)
                pa = np.stack([va["x"], va["y"], va["z"]], axis=1).astype(float)
                pb = np.stack([vb["x"], vb["y"], vb["z"]], axis=1).astype(float)
                ca = np.stack([va["cx"], va["cy"], va["cz"]], axis=1).astype(float)
                cb = np.stack([vb["cx"], vb["cy"], vb["cz"]], axis=1).astype(float)
                target_of = np.empty(len(pa), dtype=int)
                for part in np.unique(va["part"]):
                    ia, ib = np.where(va["part"] == part)[0], np.where(vb["part"] == part)[0]
                    target_of[ia] = ib[cKDTree(cb[ib]).query(ca[ia])[1]]
                for name, tool in (("warpgrasp", warpgrasp), ("open3d", open3d)):
                    m, seconds = tool(src, dst)
                    error = np.linalg.norm(apply(m, pa) - pb[target_of], axis=1).mean()
                    rows["category"][name].append((seconds, error))
    print(f"{'pairs':10} {'method':10} {'median time s':>14} {'median error mm':>16} {'p90 error mm':>13}")
    for kind, by_method in rows.items():
        for name, values in by_method.items():
            t = np.array([v[0] for v in values])
            e = np.array([v[1] for v in values]) * 1e3
            print(f"{kind:10} {name:10} {np.median(t):14.3f} {np.median(e):16.2f} {np.percentile(e, 90):13.2f}")


if __name__ == "__main__":
    main()
