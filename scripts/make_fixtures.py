#!/usr/bin/env python3
"""Writes the small committed test meshes (tests/fixtures/) and the demo mesh (datasets/demo/).

Run from the repository root: python3 scripts/make_fixtures.py. Standard library only; the
output is deterministic, so rerunning it changes nothing.
"""
import math
import os
import struct

FIX = "tests/fixtures"
DEMO = "datasets/demo"

# Unit cube [0, 1]^3 as six quads, counter-clockwise seen from outside.
CUBE_V = [(x, y, z) for z in (0, 1) for y in (0, 1) for x in (0, 1)]  # index = x + 2y + 4z
CUBE_QUADS = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
CUBE_T = [t for a, b, c, d in CUBE_QUADS for t in ((a, b, c), (a, c, d))]


def write(path, text, mode="w"):
    with open(path, mode) as f:
        f.write(text)


def obj(vertices, faces, comment):
    lines = [f"# {comment}"]
    lines += [f"v {' '.join(str(c) for c in v)}" for v in vertices]
    lines += ["f " + " ".join(str(i + 1) for i in f) for f in faces]
    return "\n".join(lines) + "\n"


def stl_ascii(vertices, triangles, name):
    out = [f"solid {name}"]
    for t in triangles:
        out += ["  facet normal 0 0 0", "    outer loop"]
        out += [f"      vertex {' '.join(str(c) for c in vertices[i])}" for i in t]
        out += ["    endloop", "  endfacet"]
    return "\n".join(out + [f"endsolid {name}"]) + "\n"


def stl_binary(vertices, triangles):
    data = b"warpgrasp test fixture".ljust(80, b" ") + struct.pack("<I", len(triangles))
    for t in triangles:
        data += struct.pack("<3f", 0, 0, 0)
        for i in t:
            data += struct.pack("<3f", *vertices[i])
        data += b"\0\0"
    return data


def icosphere(subdivisions):
    p = (1 + 5 ** 0.5) / 2
    v = [(-1, p, 0), (1, p, 0), (-1, -p, 0), (1, -p, 0), (0, -1, p), (0, 1, p), (0, -1, -p),
         (0, 1, -p), (p, 0, -1), (p, 0, 1), (-p, 0, -1), (-p, 0, 1)]
    v = [tuple(c / math.sqrt(sum(x * x for x in q)) for c in q) for q in v]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9),
         (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(subdivisions):
        mid = {}

        def m(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                q = [(v[a][k] + v[b][k]) / 2 for k in range(3)]
                n = math.sqrt(sum(x * x for x in q))
                v.append(tuple(x / n for x in q))
                mid[key] = len(v) - 1
            return mid[key]

        f = [t for a, b, c in f for t in (
            (a, m(a, b), m(c, a)), (b, m(b, c), m(a, b)), (c, m(c, a), m(b, c)),
            (m(a, b), m(b, c), m(c, a)))]
    return v, f


def ply_sphere(binary):
    """A 0.05 m sphere with normals, a part label and a double-precision canonical coordinate."""
    v, f = icosphere(2)
    v = [tuple(0.05 * c for c in q) for q in v]
    header = [
        "ply",
        "format binary_little_endian 1.0" if binary else "format ascii 1.0",
        "comment warpgrasp test fixture: sphere r = 0.05 m with extra vertex properties",
        f"element vertex {len(v)}",
        "property float x", "property float y", "property float z",
        "property float nx", "property float ny", "property float nz",
        "property uchar part", "property double canonical_u",
        f"element face {len(f)}",
        "property list uchar int vertex_indices",
        "end_header",
    ]
    head = ("\n".join(header) + "\n").encode()
    rows = [(q, tuple(c / 0.05 for c in q), 1 if q[2] >= 0 else 0, q[0] / 0.05) for q in v]
    if binary:
        body = b"".join(struct.pack("<6fBd", *q, *n, part, u) for q, n, part, u in rows)
        body += b"".join(struct.pack("<B3i", 3, *t) for t in f)
        return head + body
    body = "".join(f"{' '.join(f'{c:.9g}' for c in (*q, *n))} {part} {u!r}\n" for q, n, part, u in rows)
    body += "".join(f"3 {a} {b} {c}\n" for a, b, c in f)
    return head + body.encode()


def bottle():
    """A bottle-like solid of revolution (m): body, shoulder, neck. Closed, outward."""
    profile = [(0.0, 0.0), (0.035, 0.0), (0.036, 0.01), (0.036, 0.14), (0.03, 0.17),
               (0.014, 0.19), (0.013, 0.22), (0.0, 0.22)]
    segments = 32
    v, f = [], []
    ring = []
    for r, z in profile:
        if r == 0.0:
            v.append((0.0, 0.0, z))
            ring.append([len(v) - 1] * segments)
        else:
            ring.append(list(range(len(v), len(v) + segments)))
            v += [(round(r * math.cos(2 * math.pi * k / segments), 9),
                   round(r * math.sin(2 * math.pi * k / segments), 9), z) for k in range(segments)]
    for lower, upper in zip(ring, ring[1:]):
        for k in range(segments):
            a, b = lower[k], lower[(k + 1) % segments]
            c, d = upper[(k + 1) % segments], upper[k]
            if a != b:
                f.append((a, b, c))
            if c != d:
                f.append((a, c, d))
    return v, f


def main():
    os.makedirs(FIX, exist_ok=True)
    os.makedirs(DEMO, exist_ok=True)
    quads = [tuple(q) for q in CUBE_QUADS]
    write(f"{FIX}/cube.obj", obj(CUBE_V, quads, "unit cube [0,1]^3 as quads, outward"))
    inside_out = [tuple(reversed(t)) for t in CUBE_T]
    write(f"{FIX}/cube_inside_out.obj", obj(CUBE_V, inside_out, "unit cube, every face inward"))
    write(f"{FIX}/cube_ascii.stl", stl_ascii(CUBE_V, CUBE_T, "cube"))
    binary = stl_binary(CUBE_V, CUBE_T)
    write(f"{FIX}/cube_binary.stl", binary, "wb")
    write(f"{FIX}/truncated_binary.stl", binary[:-30], "wb")
    write(f"{FIX}/sphere_ascii.ply", ply_sphere(False), "wb")
    write(f"{FIX}/sphere_binary.ply", ply_sphere(True), "wb")
    broken = CUBE_T[:-1] + [(0, 1, 8)]
    write(f"{FIX}/broken_faces.obj", obj(CUBE_V, broken, "face 12 refers to vertex 9 of 8"))
    nan = [(0, 0, 0), (1, 0, 0), ("nan", 1, 0)]
    write(f"{FIX}/nan_vertex.obj", obj(nan, [(0, 1, 2)], "vertex 2 is NaN"))
    write(f"{FIX}/inf_vertex.stl", stl_ascii([(0, 0, 0), (1, 0, 0), (0, "inf", 0)], [(0, 1, 2)], "inf"))
    write(f"{FIX}/no_triangles.obj", "# vertices and a line, no faces\nv 0 0 0\nv 1 0 0\nl 1 2\n")
    degenerate = CUBE_T + [(0, 1, 1), (0, 1, 0)]
    write(f"{FIX}/degenerate.obj", obj(CUBE_V, degenerate, "unit cube plus two zero-area faces"))
    write(f"{FIX}/malformed.obj", "v 0 0 0\nv 1 0 zero\nv 0 1 0\nf 1 2 3\n")
    ply = ply_sphere(False).decode()
    write(f"{FIX}/truncated.ply", ply[: ply.index("end_header") + 200])
    v, f = bottle()
    write(f"{DEMO}/bottle.obj", obj(v, f, "warpgrasp demo: a bottle-like solid of revolution, metres"))


if __name__ == "__main__":
    main()
