#!/usr/bin/env python3
"""Independent check of `interlock voxelize` output: numpy only, none of our code.

    python3 -m pip install numpy          # the one dependency
    python3 scripts/check_voxelize.py INPUT_MESH.obj[.gz] OUT_DIR [--strict]

Reads OUT_DIR/volume.vol and OUT_DIR/optimized.obj (grid centred at the origin) and measures:
* every voxel's material by ray parity along z (8x8 rays per voxel, 8 depth samples each);
* the mesh's vertices outside the grid (material in no voxel);
* the outer layers of the grid without a filled voxel (the model must span the grid);
* the symmetric Hausdorff distance between the input (moved by the report's transform) and the
  optimised mesh, vertex to nearest vertex, in voxels.
Prints one JSON line. With --strict it exits 1 unless every empty voxel holds at most 0.02, every
filled one at least 0.25, no vertex is outside the grid, no outer layer is empty and the Hausdorff
distance is at most half a voxel.
"""
import gzip
import json
import sys

import numpy as np


def read_obj(path):
    v, f = [], []
    for line in (gzip.open(path, "rt") if path.endswith(".gz") else open(path)):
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
    return np.array(v, dtype=float), np.array(f, dtype=int)


def occupancy(v, f, dims, w, s=8):
    """Material of every voxel (z, y, x order) by the parity of vertical rays."""
    origin = -np.array(dims) * w / 2
    tri = v[f]
    occ = np.zeros(dims[::-1])
    ax, ay = tri[:, :, 0], tri[:, :, 1]
    tx0, tx1 = ax.min(axis=1), ax.max(axis=1)
    ty0, ty1 = ay.min(axis=1), ay.max(axis=1)
    zs = origin[2] + (np.arange(dims[2] * s) + 0.5) * w / s
    for cy in range(dims[1]):
        for cx in range(dims[0]):
            # Only the triangles over this column of voxels can meet its rays.
            x0, y0 = origin[0] + cx * w, origin[1] + cy * w
            near = (tx1 >= x0) & (tx0 <= x0 + w) & (ty1 >= y0) & (ty0 <= y0 + w)
            t, bx, by = tri[near], ax[near], ay[near]
            d = (by[:, 1] - by[:, 2]) * (bx[:, 0] - bx[:, 2]) + (bx[:, 2] - bx[:, 1]) * (by[:, 0] - by[:, 2])
            ok = np.abs(d) > 1e-15
            dd = np.where(ok, d, 1)
            for iy in range(s):
                y = y0 + (iy + 0.5) * w / s
                for ix in range(s):
                    x = x0 + (ix + 0.5) * w / s
                    l1 = ((by[:, 1] - by[:, 2]) * (x - bx[:, 2]) + (bx[:, 2] - bx[:, 1]) * (y - by[:, 2])) / dd
                    l2 = ((by[:, 2] - by[:, 0]) * (x - bx[:, 2]) + (bx[:, 0] - bx[:, 2]) * (y - by[:, 2])) / dd
                    l3 = 1 - l1 - l2
                    hit = ok & (l1 >= 0) & (l2 >= 0) & (l3 >= 0)
                    z = np.sort(l1[hit] * t[hit, 0, 2] + l2[hit] * t[hit, 1, 2] + l3[hit] * t[hit, 2, 2])
                    inside = (np.searchsorted(z, zs) % 2) == 1
                    occ[:, cy, cx] += inside.reshape(dims[2], s).sum(axis=1)
    return occ / s**3


def nearest_distance(a, b, cell):
    """For every point of a, the distance to its nearest point of b (b hashed into cubes of size
    cell, searched ring by ring: exact, and fast for meshes of tens of thousands of vertices)."""
    keys = np.floor(b / cell).astype(np.int64)
    order = np.lexsort(keys.T[::-1])
    keys, pts = keys[order], b[order]
    uniq, start, count = np.unique(keys, axis=0, return_index=True, return_counts=True)
    table = {tuple(k): (s, s + c) for k, s, c in zip(uniq.tolist(), start.tolist(), count.tolist())}
    out = np.full(len(a), np.inf)
    ka = np.floor(a / cell).astype(np.int64)
    for i, (p, k) in enumerate(zip(a, ka)):
        best = np.inf
        for r in range(64):
            # A point in ring r is at least (r - 1) cells away.
            if r > 0 and np.sqrt(best) <= (r - 1) * cell:
                break
            for dz in range(-r, r + 1):
                for dy in range(-r, r + 1):
                    for dx in range(-r, r + 1):
                        if max(abs(dx), abs(dy), abs(dz)) != r:
                            continue
                        hit = table.get((k[0] + dx, k[1] + dy, k[2] + dz))
                        if hit:
                            q = pts[hit[0]:hit[1]]
                            best = min(best, float(((q - p) ** 2).sum(axis=1).min()))
        out[i] = np.sqrt(best)
    return out


def empty_outer_layers(labels):
    """Outer layers (z, y, x array) without a filled voxel, as 'x = 0' and so on."""
    out = []
    for axis, name in ((2, "x"), (1, "y"), (0, "z")):
        n = labels.shape[axis]
        for layer in sorted({0, n - 1}):
            if not np.take(labels, layer, axis=axis).any():
                out.append(f"{name} = {layer}")
    return out


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    strict = "--strict" in sys.argv[1:]
    if len(args) != 2:
        sys.exit(__doc__)
    mesh_in, out = args
    words = open(f"{out}/volume.vol").read().split()
    dims = [int(x) for x in words[:3]]
    w = float(words[3])
    labels = np.array([int(float(x)) for x in words[6:6 + dims[0] * dims[1] * dims[2]]]).reshape(dims[::-1])
    v, f = read_obj(f"{out}/optimized.obj")
    occ = occupancy(v, f, dims, w)
    filled, empty = occ[labels > 0], occ[labels == 0]
    half = np.array(dims) * w / 2
    outside = int((np.abs(v) > half * (1 + 1e-9)).any(axis=1).sum())
    report = json.load(open(f"{out}/report.json"))
    v0, _ = read_obj(mesh_in)
    t = report["transform"]
    v0 = v0 * t["scale"] + np.array(t["translation"])
    cell = w / 4
    hausdorff = max(nearest_distance(v0, v, cell).max(), nearest_distance(v, v0, cell).max()) / w
    result = {
        "filled": int((labels > 0).sum()),
        "voxel_size": w,
        "empty_outer_layers": empty_outer_layers(labels > 0),
        "min_filled": round(float(filled.min()), 4),
        "max_empty": round(float(empty.max()), 4) if empty.size else 0.0,
        "filled_below_0.25": int((filled < 0.25).sum()),
        "empty_above_0.02": int((empty > 0.02).sum()),
        "vertices_outside_grid": outside,
        "hausdorff_voxels": round(float(hausdorff), 4),
    }
    print(json.dumps(result))
    ok = (result["filled_below_0.25"] == 0 and result["empty_above_0.02"] == 0 and outside == 0
          and not result["empty_outer_layers"] and hausdorff <= 0.5)
    if strict and not ok:
        sys.exit(1)


if __name__ == "__main__":
    main()
