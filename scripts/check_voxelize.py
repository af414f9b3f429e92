#!/usr/bin/env python3
"""Independent check of `interlock voxelize` output (numpy + scipy, none of our code).

    python3 scripts/check_voxelize.py INPUT_MESH.obj OUT_DIR

Reads OUT_DIR/volume.vol and OUT_DIR/optimized.obj (grid centred at the origin), measures every
voxel's material by ray parity along z (8x8 rays per voxel, 8 depth samples), and the symmetric
Hausdorff distance between the input and the optimised mesh (vertices to the other surface's
nearest vertex, via a k-d tree), after moving the input by the report's transform.
"""
import json
import sys

import numpy as np
from scipy.spatial import cKDTree


def read_obj(path):
    v, f = [], []
    for line in open(path):
        w = line.split()
        if not w:
            continue
        if w[0] == "v":
            v.append([float(x) for x in w[1:4]])
        elif w[0] == "f":
            idx = [int(x.split("/")[0]) for x in w[1:]]
            idx = [i - 1 if i > 0 else len(v) + i for i in idx]
            for k in range(1, len(idx) - 1):
                f.append([idx[0], idx[k], idx[k + 1]])
    return np.array(v), np.array(f)


def occupancy(v, f, dims, w, s=8):
    origin = -np.array(dims) * w / 2
    tri = v[f]
    occ = np.zeros(dims[::-1])  # z, y, x
    ax, ay = tri[:, :, 0], tri[:, :, 1]
    for iy in range(dims[1] * s):
        y = origin[1] + (iy + 0.5) * w / s
        for ix in range(dims[0] * s):
            x = origin[0] + (ix + 0.5) * w / s
            # Barycentric test of the vertical line (x, y) against every triangle.
            d = (ay[:, 1] - ay[:, 2]) * (ax[:, 0] - ax[:, 2]) + (ax[:, 2] - ax[:, 1]) * (ay[:, 0] - ay[:, 2])
            ok = np.abs(d) > 1e-15
            l1 = ((ay[:, 1] - ay[:, 2]) * (x - ax[:, 2]) + (ax[:, 2] - ax[:, 1]) * (y - ay[:, 2])) / np.where(ok, d, 1)
            l2 = ((ay[:, 2] - ay[:, 0]) * (x - ax[:, 2]) + (ax[:, 0] - ax[:, 2]) * (y - ay[:, 2])) / np.where(ok, d, 1)
            l3 = 1 - l1 - l2
            hit = ok & (l1 >= 0) & (l2 >= 0) & (l3 >= 0)
            z = np.sort(l1[hit] * tri[hit, 0, 2] + l2[hit] * tri[hit, 1, 2] + l3[hit] * tri[hit, 2, 2])
            zs = origin[2] + (np.arange(dims[2] * s) + 0.5) * w / s
            inside = (np.searchsorted(z, zs) % 2) == 1
            occ[:, iy // s, ix // s] += inside.reshape(dims[2], s).sum(axis=1)
    return occ / s**3


def main():
    mesh_in, out = sys.argv[1], sys.argv[2]
    words = open(f"{out}/volume.vol").read().split()
    dims = [int(x) for x in words[:3]]
    w = float(words[3])
    labels = np.array([int(x) for x in words[6:6 + dims[0] * dims[1] * dims[2]]]).reshape(dims[::-1])
    v, f = read_obj(f"{out}/optimized.obj")
    occ = occupancy(v, f, dims, w)
    filled, empty = occ[labels > 0], occ[labels == 0]
    report = json.load(open(f"{out}/report.json"))
    v0, _ = read_obj(mesh_in)
    t = report["transform"]
    v0 = v0 * t["scale"] + np.array(t["translation"])
    a, b = cKDTree(v0).query(v)[0].max(), cKDTree(v).query(v0)[0].max()
    print(json.dumps({
        "min_filled": round(float(filled.min()), 4), "max_empty": round(float(empty.max()), 4),
        "filled_below_0.25": int((filled < 0.25).sum()), "empty_above_0.02": int((empty > 0.02).sum()),
        "hausdorff_voxels": round(float(max(a, b) / w), 4),
    }))


if __name__ == "__main__":
    main()
