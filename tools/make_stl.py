#!/usr/bin/env python3
"""Writes the meshes shipped in cases/3d/meshes/ (standard library only).

  cube.stl   ASCII, the unit cube [0, 1]^3 (12 triangles)
  wedge.stl  binary, a ramp: the right triangle (0, 0), (0.2, 0), (0.2, 0.08)
             in the x-z plane extruded over y in [0, 0.2] m (8 triangles)

Triangles run counter-clockwise seen from outside (outward normals), as
damsph's closedness check expects a consistently oriented surface.

    /usr/bin/python3 tools/make_stl.py [OUTDIR]   (default cases/3d/meshes)
"""
import os
import struct
import sys


def quad(a, b, c, d):
    """Two triangles of the quad a-b-c-d (counter-clockwise from outside)."""
    return [(a, b, c), (a, c, d)]


def cube():
    v = {(i, j, k): (float(i), float(j), float(k)) for i in (0, 1) for j in (0, 1) for k in (0, 1)}
    t = []
    t += quad(v[0, 0, 0], v[0, 1, 0], v[1, 1, 0], v[1, 0, 0])  # z = 0, normal -z
    t += quad(v[0, 0, 1], v[1, 0, 1], v[1, 1, 1], v[0, 1, 1])  # z = 1, +z
    t += quad(v[0, 0, 0], v[1, 0, 0], v[1, 0, 1], v[0, 0, 1])  # y = 0, -y
    t += quad(v[0, 1, 0], v[0, 1, 1], v[1, 1, 1], v[1, 1, 0])  # y = 1, +y
    t += quad(v[0, 0, 0], v[0, 0, 1], v[0, 1, 1], v[0, 1, 0])  # x = 0, -x
    t += quad(v[1, 0, 0], v[1, 1, 0], v[1, 1, 1], v[1, 0, 1])  # x = 1, +x
    return t


def wedge(length=0.2, height=0.08, width=0.2):
    p0, p1, p2 = (0.0, 0.0), (length, 0.0), (length, height)  # (x, z)
    def at(p, y):
        return (p[0], y, p[1])
    t = []
    t.append((at(p0, 0), at(p1, 0), at(p2, 0)))          # y = 0 side, normal -y
    t.append((at(p0, width), at(p2, width), at(p1, width)))  # y = width side, +y
    t += quad(at(p0, 0), at(p0, width), at(p1, width), at(p1, 0))  # floor, -z
    t += quad(at(p1, 0), at(p1, width), at(p2, width), at(p2, 0))  # back, +x
    t += quad(at(p2, 0), at(p2, width), at(p0, width), at(p0, 0))  # slope
    return t


def normal(tri):
    a, b, c = tri
    u = [b[i] - a[i] for i in range(3)]
    w = [c[i] - a[i] for i in range(3)]
    n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
    s = sum(x * x for x in n) ** 0.5
    return [x / s for x in n]


def write_ascii(path, name, tris):
    with open(path, "w") as f:
        f.write(f"solid {name}\n")
        for tri in tris:
            f.write("  facet normal {:g} {:g} {:g}\n    outer loop\n".format(*normal(tri)))
            for v in tri:
                f.write("      vertex {!r} {!r} {!r}\n".format(*v))
            f.write("    endloop\n  endfacet\n")
        f.write(f"endsolid {name}\n")


def write_binary(path, name, tris):
    with open(path, "wb") as f:
        f.write(name.encode().ljust(80, b" ")[:80])
        f.write(struct.pack("<I", len(tris)))
        for tri in tris:
            f.write(struct.pack("<3f", *normal(tri)))
            for v in tri:
                f.write(struct.pack("<3f", *v))
            f.write(b"\0\0")


if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "cases", "3d", "meshes")
    os.makedirs(out, exist_ok=True)
    write_ascii(os.path.join(out, "cube.stl"), "cube", cube())
    write_binary(os.path.join(out, "wedge.stl"), "wedge ramp 0.2 x 0.2 x 0.08 m", wedge())
