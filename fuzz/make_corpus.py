#!/usr/bin/env python3
"""Writes the small seed corpora in fuzz/corpus/<target>/ (committed; rerun to regenerate).

Each seed is a small valid file exercising one feature of its reader, so that the fuzzer starts
from inputs that get past the header checks.
"""
import json
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def write(target, name, data):
    path = os.path.join(HERE, "corpus", target, name)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def pcd_header(fields, sizes, types, counts, width, height, data, viewpoint="0 0 0 1 0 0 0"):
    return (
        "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
        f"FIELDS {' '.join(fields)}\nSIZE {' '.join(map(str, sizes))}\n"
        f"TYPE {' '.join(types)}\nCOUNT {' '.join(map(str, counts))}\n"
        f"WIDTH {width}\nHEIGHT {height}\nVIEWPOINT {viewpoint}\n"
        f"POINTS {width * height}\nDATA {data}\n"
    )


def lzf_literal(raw):
    """LZF stream made of literal runs only (valid, if not compressed)."""
    out = bytearray()
    for i in range(0, len(raw), 32):
        chunk = raw[i:i + 32]
        out.append(len(chunk) - 1)
        out += chunk
    return bytes(out)


def lzf_repeat(raw_unit, copies):
    """One literal unit, then back references repeating it (exercises the overlap copy)."""
    out = bytearray([len(raw_unit) - 1]) + raw_unit
    remaining = len(raw_unit) * (copies - 1)
    back = len(raw_unit) - 1
    while remaining > 0:
        n = min(remaining, 264)
        length = n - 2
        if length < 7:
            out.append((length << 5) | (back >> 8))
        else:
            out.append((7 << 5) | (back >> 8))
            out.append(length - 7)
        out.append(back & 0xFF)
        remaining -= n
    return bytes(out)


def pcd_seeds():
    pts = [(1.0, 2.0, 3.0, 0.5), (math.nan, math.nan, math.nan, math.nan),
           (-1.5, 0.25, 4.0, 0.9), (0.0, -0.0, 1e-3, 0.0)]
    ascii_rows = "\n".join(" ".join("nan" if math.isnan(v) else repr(v) for v in p) for p in pts)
    write("pcd", "ascii-2x2.pcd",
          pcd_header(["x", "y", "z", "intensity"], [4] * 4, ["F"] * 4, [1] * 4, 2, 2, "ascii")
          + ascii_rows + "\n")
    binary = b"".join(struct.pack("<4f", *p) for p in pts)
    write("pcd", "binary-2x2.pcd",
          pcd_header(["x", "y", "z", "intensity"], [4] * 4, ["F"] * 4, [1] * 4, 2, 2, "binary",
                     "1 2 3 0.7071068 0 0 0.7071068").encode() + binary)
    # binary_compressed: field-major x..., y..., z..., intensity...
    field_major = b"".join(struct.pack("<4f", *[p[f] for p in pts]) for f in range(4))
    comp = lzf_literal(field_major)
    write("pcd", "compressed-2x2.pcd",
          pcd_header(["x", "y", "z", "intensity"], [4] * 4, ["F"] * 4, [1] * 4, 2, 2,
                     "binary_compressed").encode()
          + struct.pack("<II", len(comp), len(field_major)) + comp)
    unit = struct.pack("<f", 2.0)
    comp = lzf_repeat(unit, 3 * 16)
    write("pcd", "compressed-repeat-4x4.pcd",
          pcd_header(["x", "y", "z"], [4] * 3, ["F"] * 3, [1] * 3, 4, 4,
                     "binary_compressed").encode()
          + struct.pack("<II", len(comp), 3 * 16 * 4) + comp)
    # Extra fields of other types and counts, skipped by the reader; float64 xyz; u8 intensity.
    rows = []
    for i, p in enumerate(pts[:2]):
        rows.append(struct.pack("<3d", *p[:3]) + struct.pack("<B", i) + struct.pack("<I", 0xFF00FF)
                    + struct.pack("<3h", 1, -2, 3))
    write("pcd", "binary-mixed-types-1x2.pcd",
          pcd_header(["x", "y", "z", "intensity", "rgb", "normal"], [8, 8, 8, 1, 4, 2],
                     ["F", "F", "F", "U", "U", "I"], [1, 1, 1, 1, 1, 3], 2, 1, "binary").encode()
          + b"".join(rows))
    write("pcd", "ascii-unorganized-3.pcd",
          "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nPOINTS 3\nDATA ascii\n"
          "1 2 3\n4 5 6\n+7 8e-1 inf\n")


def ply_seeds():
    write("ply", "ascii-2.ply",
          "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
          "property float z\nproperty float intensity\nelement face 1\n"
          "property list uchar int vertex_indices\nend_header\n1 2 3 0.5\n4 5 6 1\n3 0 1 1\n")
    h = (b"ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\n"
         b"property float y\nproperty float z\nend_header\n")
    write("ply", "binary-le-2.ply", h + struct.pack("<6f", 1, 2, 3, 4, 5, 6))
    h = (b"ply\nformat binary_big_endian 1.0\nelement face 1\nproperty list uchar int v\n"
         b"element vertex 1\nproperty double x\nproperty double y\nproperty double z\n"
         b"property ushort intensity\nend_header\n")
    write("ply", "binary-be-faces.ply",
          h + struct.pack(">B3i", 3, 0, 0, 0) + struct.pack(">3dH", 1.5, 2.5, -3.5, 7))


def pgm_seeds():
    write("pgm", "gray8-3x2.pgm", b"P5\n3 2\n255\n" + bytes([0, 1, 2, 3, 254, 255]))
    write("pgm", "gray16-2x2.pgm",
          b"P5\n# labels\n2 2\n65535\n" + struct.pack(">4H", 0, 1, 300, 65535))


SCENE_SMALL = """format: artisan-scene
version: 1
name: small
materials:
  grey: {albedo: 0.5, color: [0.5, 0.5, 0.5]}
sensor_poses:
  - {name: front, xyz: [-5, 0, 1.4], look_at: [0, 0, 1.2]}
  - {name: high, xyz: [-4, 2, 3], rpy: [0, {deg: 20}, {deg: -25}]}
objects:
  - name: wall
    role: structure
    material: grey
    pose: {xyz: [0.6, 0, 1.5], z_axis: [-1, 0, 0]}
    shape: {type: plane_patch, size: [3.0, 4.4]}
  - group: pipes
    role: pipe
    material: {albedo: 0.3}
    pose: {xyz: [0, 0, 0], rpy: [0, 0, {rad: 0.1}]}
    objects:
      - name: pipe-A
        pose: {xyz: [0, 0.4, 2.15]}
        shape: {type: cylinder, radius: {inch: 1.89}, length: 1.1, capped: false}
      - group: inner
        objects:
          - name: elbow
            shape: {type: torus_segment, major_radius: 0.3, minor_radius: 0.05, sweep: {deg: 90}}
"""

SCENE_SHAPES = """format: artisan-scene
version: 1
objects:
  - {name: b, shape: {type: box, size: [1, {cm: 20}, {mm: 300}]}}
  - {name: s, role: tank, shape: {type: sphere, radius: {ft: 1}}}
  - {name: c, role: valve, shape: {type: cone, radius_bottom: 0.2, radius_top: 0, length: 0.5}}
  - {name: m, shape: {type: mesh, path: missing.obj, scale: 2}}
"""


def scene_seeds():
    write("scene", "small.yaml", SCENE_SMALL)
    write("scene", "shapes.yaml", SCENE_SHAPES)
    write("scene", "minimal.yaml", "format: artisan-scene\nversion: 1\n")


def world_seeds():
    world = {
        "format": "artisan-world", "version": 1, "units": "m",
        "primitives": [
            {"id": "cyl-1", "type": "cylinder", "radius": 0.051, "radius_quadric": None,
             "axis": {"point": [1, 2, 3], "direction": [0, 0, 1]}, "extent": [-0.5, 0.5],
             "fit_rms": 0.004, "points": 812, "status": "accepted",
             "sigma": {"radius": 0.002, "axis_deg": 0.4, "position": None},
             "source": {"scans": ["a.pcd"], "region": 17}},
            {"id": "pl-1", "type": "plane", "normal": [1, 0, 0], "offset": 2.5,
             "boundary": [[2.5, 0, 0], [2.5, 1, 0], [2.5, 1, 1]], "fit_rms": 0.003,
             "points": 20311, "status": "candidate"},
            {"id": "quad-1", "type": "quadric", "coefficients": [1, 1, 0, 0, 0, 0, 0, 0, 0, -1],
             "status": "rejected"},
        ]}
    write("world", "three-primitives.json", json.dumps(world, indent=1))
    write("world", "sphere.json", json.dumps({
        "format": "artisan-world", "version": 1, "units": "m",
        "primitives": [
            {"id": "sph-1", "type": "sphere", "center": [5, 0.2, 1.1], "radius": 0.25,
             "fit_rms": 0.005, "points": 420, "status": "candidate",
             "sigma": {"radius": 0.001, "axis_deg": None, "position": 0.002},
             "source": {"scans": ["a.pcd"], "region": 4}}]}, indent=1))
    write("world", "box.json", json.dumps({
        "format": "artisan-world", "version": 1, "units": "m",
        "primitives": [
            {"id": "box-1", "type": "box", "center": [4, -1, 0.25],
             "orientation": [0.9238795, 0, 0, 0.3826834], "size": [0.6, 0.4, 0.5],
             "faces": ["pl-3", "pl-7"], "face_regions": [3, 7], "fit_rms": 0.004,
             "points": 900, "status": "accepted", "source": {"scans": ["a.pcd"], "region": 3}}]},
        indent=1))
    write("world", "torus.json", json.dumps({
        "format": "artisan-world", "version": 1, "units": "m",
        "primitives": [
            {"id": "tor-1", "type": "torus_segment", "center": [5, 0.3, 0.9],
             "orientation": [0.7071068, 0, -0.7071068, 0], "major_radius": 0.25,
             "minor_radius": 0.1, "sweep": 1.5707963, "joins": ["cyl-1", "cyl-2"],
             "fit_rms": 0.005, "points": 144, "status": "candidate",
             "sigma": {"radius": 0.001, "axis_deg": 0.5, "position": 0.003},
             "source": {"scans": ["a.pcd"], "region": -1}}]}, indent=1))
    write("world", "cone.json", json.dumps({
        "format": "artisan-world", "version": 1, "units": "m",
        "primitives": [
            {"id": "cone-1", "type": "cone",
             "axis": {"point": [5, 0, 1], "direction": [0, 1, 0]}, "extent": [-0.2, 0.2],
             "radii": [0.15, 0.08], "fit_rms": 0.005, "points": 640, "status": "candidate",
             "sigma": {"radius": 0.001, "axis_deg": 0.3, "position": 0.002},
             "source": {"scans": ["a.pcd"], "region": 9}}]}, indent=1))
    write("world", "empty.json", json.dumps({"format": "artisan-world", "version": 1,
                                             "primitives": []}))


if __name__ == "__main__":
    pcd_seeds()
    ply_seeds()
    pgm_seeds()
    scene_seeds()
    world_seeds()
