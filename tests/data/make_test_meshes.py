#!/usr/bin/env python3
"""Writes the small hand-made test meshes of tests/data (run once; outputs are committed).

tetrahedron.obj, octahedron.off, grid_disk.obj (4x4 quads), torus.obj (6x4),
cube_grid.{obj,off,ply} + cube_grid_le.ply / cube_grid_be.ply (binary, with extra
properties and an extra element to exercise skipping) and cube_grid_Th_hat (eight
3pi/2 corner cones), and the malformed inputs in bad/. Written by the bdflat team.
"""
import math
import random
import struct

TWO_PI = "%.17g" % (2 * math.pi)


def write_obj(path, verts, faces, header="", extra=""):
    with open(path, "w") as f:
        if header:
            f.write(header)
        for v in verts:
            f.write("v %.17g %.17g %.17g\n" % tuple(v))
        f.write(extra)
        for t in faces:
            f.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))


def cube_grid(n):
    verts, index, faces = [], {}, []

    def vid(p):
        key = tuple(round(c * n) for c in p)
        if key not in index:
            index[key] = len(verts)
            verts.append(p)
        return index[key]

    for axis in range(3):
        for s in (-1.0, 1.0):
            u_ax, v_ax = (axis + 1) % 3, (axis + 2) % 3
            if s < 0:
                u_ax, v_ax = v_ax, u_ax  # keep (u x v) = s * e_axis: outward ccw
            ids = {}
            for i in range(n + 1):
                for j in range(n + 1):
                    p = [0.0, 0.0, 0.0]
                    p[axis] = s
                    p[u_ax] = -1.0 + 2.0 * i / n
                    p[v_ax] = -1.0 + 2.0 * j / n
                    ids[i, j] = vid(p)
            for i in range(n):
                for j in range(n):
                    a, b, c, d = ids[i, j], ids[i + 1, j], ids[i + 1, j + 1], ids[i, j + 1]
                    faces += [(a, b, c), (a, c, d)]
    return verts, faces


def torus(n, m):
    verts, faces = [], []
    for j in range(m):
        for i in range(n):
            u, v = 2 * math.pi * i / n, 2 * math.pi * j / m
            r = 2 + math.cos(v)
            verts.append((r * math.cos(u), r * math.sin(u), math.sin(v)))
    vid = lambda i, j: (j % m) * n + (i % n)
    for j in range(m):
        for i in range(n):
            faces += [(vid(i, j), vid(i + 1, j), vid(i + 1, j + 1)), (vid(i, j), vid(i + 1, j + 1), vid(i, j + 1))]
    return verts, faces


def grid(nx, ny):
    verts = [(i / nx, j / ny, 0.0) for j in range(ny + 1) for i in range(nx + 1)]
    vid = lambda i, j: j * (nx + 1) + i
    faces = []
    for j in range(ny):
        for i in range(nx):
            faces += [(vid(i, j), vid(i + 1, j), vid(i + 1, j + 1)), (vid(i, j), vid(i + 1, j + 1), vid(i, j + 1))]
    return verts, faces


def write_off(path, verts, faces):
    with open(path, "w") as f:
        f.write("OFF\n# written by make_test_meshes.py\n%d %d 0\n" % (len(verts), len(faces)))
        for v in verts:
            f.write("%.17g %.17g %.17g\n" % tuple(v))
        for t in faces:
            f.write("3 %d %d %d\n" % t)


def ply_header(fmt, nv, nf):
    return ("ply\nformat %s 1.0\ncomment written by make_test_meshes.py\n"
            "element vertex %d\nproperty double x\nproperty float nx\nproperty double y\n"
            "property list uchar int extra_list\nproperty double z\nproperty uchar red\n"
            "element face %d\nproperty uchar flags\nproperty list uchar uint vertex_indices\n"
            "property float quality\nelement edge 2\nproperty int vertex1\nproperty int vertex2\n"
            "end_header\n" % (fmt, nv, nf))


def write_ply_binary(path, verts, faces, endian):
    e = "<" if endian == "little" else ">"
    with open(path, "wb") as f:
        f.write(ply_header("binary_%s_endian" % endian, len(verts), len(faces)).encode())
        for k, v in enumerate(verts):
            # x, nx, y, extra_list (k % 3 ints), z, red
            f.write(struct.pack(e + "dfdB", v[0], 0.5, v[1], k % 3))
            f.write(struct.pack(e + "%di" % (k % 3), *range(k % 3)))
            f.write(struct.pack(e + "dB", v[2], 200))
        for t in faces:
            f.write(struct.pack(e + "BB3If", 7, 3, t[0], t[1], t[2], 0.25))
        f.write(struct.pack(e + "4i", 0, 1, 1, 2))


def write_ply_ascii(path, verts, faces):
    with open(path, "w") as f:
        f.write(ply_header("ascii", len(verts), len(faces)))
        for k, v in enumerate(verts):
            f.write("%.17g 0.5 %.17g %d %s %.17g 200\n" % (v[0], v[1], k % 3, " ".join(str(i) for i in range(k % 3)), v[2]))
        for t in faces:
            f.write("7 3 %d %d %d 0.25\n" % t)
        f.write("0 1\n1 2\n")


TET_V = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
TET_F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def main():
    write_obj("tetrahedron.obj", TET_V, TET_F, "# tetrahedron, chi = 2\n")
    oct_v = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
    oct_f = [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4), (2, 0, 5), (1, 2, 5), (3, 1, 5), (0, 3, 5)]
    write_off("octahedron.off", oct_v, oct_f)
    gv, gf = grid(4, 4)
    write_obj("grid_disk.obj", gv, gf, "# 5x5 vertex grid disk\n", "vn 0 0 1\ns off\ng grid\n")
    tv, tf = torus(6, 4)
    write_obj("torus.obj", tv, tf, "# 6x4 torus, genus 1\n")
    cv, cf = cube_grid(3)
    write_obj("cube_grid.obj", cv, cf, "# cube, each side a 3x3 grid; 56 vertices, 108 faces\n")
    write_off("cube_grid.off", cv, cf)
    write_ply_ascii("cube_grid.ply", cv, cf)
    write_ply_binary("cube_grid_le.ply", cv, cf, "little")
    write_ply_binary("cube_grid_be.ply", cv, cf, "big")
    with open("cube_grid_Th_hat", "w") as f:
        for v in cv:
            corner = all(abs(abs(c) - 1) < 1e-12 for c in v)
            f.write("%.17g\n" % (1.5 * math.pi if corner else 2 * math.pi))
    # malformed inputs
    write_obj("bad/polygon_face.obj", TET_V, [], "# a quad face\n", "f 1 2 3 4\n")
    write_obj("bad/nonmanifold_edge.obj", TET_V + [(1, 1, 1)], TET_F + [(0, 1, 4)])
    write_obj("bad/nonmanifold_vertex.obj", [(0, 0, 0), (1, 0, 0), (1, 1, 0), (-1, 0, 0), (-1, -1, 0)],
              [(0, 1, 2), (0, 3, 4)], "# bowtie: two triangles sharing only vertex 1\n")
    write_obj("bad/inconsistent_orientation.obj", TET_V, TET_F[:3] + [(2, 1, 3)])
    mv, mf = [], []
    n = 6
    for i in range(n):
        u = 2 * math.pi * i / n
        for s in (-0.3, 0.3):
            r = 1 + s * math.cos(u / 2)
            mv.append((r * math.cos(u), r * math.sin(u), s * math.sin(u / 2)))
    for i in range(n):
        a, b, c, d = 2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 3
        if i == n - 1:
            c, d = 1, 0
        mf += [(a, b, d), (a, d, c)]
    write_obj("bad/moebius.obj", mv, mf, "# Moebius band (non-orientable)\n")
    write_obj("bad/zero_area.obj", [(0, 0, 0), (1, 0, 0), (0, 1, 0), (2, 0, 0)], [(0, 1, 2), (0, 3, 1)])
    # Area 1e-9 passes the area test, but in double precision its lengths are 1, 1, 2.
    write_obj("bad/sliver.obj", [(0, 0, 0), (2, 0, 0), (0, 1, 0), (1, 1e-9, 0)], [(0, 1, 2), (0, 3, 1)])
    write_obj("bad/repeated_triangle.obj", gv, gf + [gf[5][1:] + gf[5][:1]])
    with open("bad/nan_coordinate.obj", "w") as f:
        f.write("v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n")
    write_obj("bad/index_out_of_range.obj", TET_V, TET_F[:3] + [(1, 2, 9)])
    with open("bad/empty.obj", "w") as f:
        f.write("# nothing here\n")
    text = open("cube_grid.obj").read()
    with open("bad/truncated.obj", "w") as f:
        f.write(text[: text.rindex("\nf ") + 7])
    text = open("cube_grid.off").read()
    with open("bad/truncated.off", "w") as f:
        f.write(text[: text.index("\n", len(text) // 2) + 1])  # ends at a line break
    data = open("cube_grid_le.ply", "rb").read()
    with open("bad/truncated.ply", "wb") as f:
        f.write(data[: len(data) - 200])
    with open("bad/polygon_face.ply", "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n")
    with open("bad/non_numeric.off", "w") as f:
        f.write("OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n")
    # cone files for tetrahedron.obj (4 vertices, chi = 2: sum of defects must be 4 pi)
    with open("bad/cones_gauss_bonnet.txt", "w") as f:
        f.write("# defects sum to 2 pi, not 4 pi\n0 %.17g\n1 %.17g\n" % (math.pi, math.pi))
    with open("bad/cones_missing_vertex.txt", "w") as f:
        f.write("# vertex 7 does not exist in tetrahedron.obj\n0 %.17g\n7 %.17g\n" % (math.pi, math.pi))
    with open("bad/cones_non_numeric.txt", "w") as f:
        f.write("0 %.17g\n1 pi\n" % math.pi)


def write_more_bad_inputs():
    """The reader corpus beyond the first cases: every reader (OBJ, OFF, PLY, cones,
    per-face bounds, reference UV, metric, CBF) gets malformed inputs of its own.
    tests/cli/bad_inputs_test.cpp runs each through the CLI (see bad/README.md)."""
    pi = math.pi
    # a valid cone file for tetrahedron.obj: its own angle sums (the right corner 3 x 90 deg,
    # the others 45 + 45 + 60 deg), so the side-file cases below start from a good run
    with open("tetrahedron_cones.txt", "w") as f:
        f.write("# tetrahedron.obj's own angle sums (a flat start)\n")
        for v, deg in enumerate((270, 150, 150, 150)):
            f.write("%d %.17g\n" % (v, deg * pi / 180))
    # meshes
    random.seed(20261218)
    with open("bad/binary_garbage.obj", "wb") as f:
        f.write(bytes(random.randrange(256) for _ in range(512)))
    for name in ("bad/zero_bytes.off", "bad/zero_bytes.ply", "bad/zero_bytes.obj"):
        open(name, "w").close()
    write_obj("bad/huge_index.obj", TET_V, TET_F[:3], "", "f 1 2 2000000000\n")
    write_obj("bad/negative_index_out_of_range.obj", TET_V, TET_F[:3], "", "f -9 1 2\n")
    write_obj("bad/zero_index.obj", TET_V, TET_F[:3], "", "f 0 1 2\n")
    write_obj("bad/two_vertex_face.obj", TET_V, TET_F[:3], "", "f 1 2\n")
    write_obj("bad/isolated_vertex.obj", TET_V + [(5, 5, 5)], TET_F, "# vertex 5 is in no face\n")
    with open("bad/inf_coordinate.obj", "w") as f:
        f.write("v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n")
    with open("bad/huge_count.off", "w") as f:
        f.write("OFF\n2000000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    with open("bad/negative_count.off", "w") as f:
        f.write("OFF\n-3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    with open("bad/no_end_header.ply", "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    with open("bad/huge_count.ply", "wb") as f:
        f.write(b"ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\n"
                b"property float y\nproperty float z\nelement face 1\n"
                b"property list uchar int vertex_indices\nend_header\n" + bytes(36))
    with open("bad/negative_index.ply", "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n")
    with open("bad/unknown_format.ply", "w") as f:
        f.write("ply\nformat ascii 9.0\nelement vertex 0\nend_header\n")
    # cone files for tetrahedron.obj (4 vertices) and grid_disk.obj (25 vertices, 16 interior... )
    with open("bad/cones_negative_index.txt", "w") as f:
        f.write("-1 %.17g\n" % pi)
    with open("bad/cones_nan_angle.txt", "w") as f:
        f.write("0 nan\n")
    with open("bad/cones_duplicate_vertex.txt", "w") as f:
        f.write("0 %.17g\n1 %.17g\n0 %.17g\n" % (pi, pi, pi))
    with open("bad/cones_nonpositive_angle.txt", "w") as f:
        f.write("0 0\n1 %.17g\n" % (2 * pi))
    with open("bad/cones_th_hat_short", "w") as f:  # 3 values for the 4 vertices of the tetrahedron
        f.write("%.17g\n%.17g\n%.17g\n" % (pi, pi, pi))
    with open("bad/cones_binary_garbage.txt", "wb") as f:
        f.write(bytes(random.randrange(256) for _ in range(256)))
    with open("bad/cones_huge_index.txt", "w") as f:
        f.write("2000000000 %.17g\n" % pi)
    # per-face bounds for tetrahedron.obj (4 faces)
    with open("bad/bounds_face_out_of_range.txt", "w") as f:
        f.write("# face 4 does not exist\n0 2 - -\n4 2 - -\n")
    with open("bad/bounds_nonpositive.txt", "w") as f:
        f.write("0 -2 - -\n")
    with open("bad/bounds_non_numeric.txt", "w") as f:
        f.write("0 two - -\n")
    with open("bad/bounds_missing_column.txt", "w") as f:
        f.write("0 2 -\n")
    # reference UV maps (V5) for grid_disk.obj
    gv, gf = grid(4, 4)
    uv = [(x, y) for (x, y, _z) in gv]
    def write_ref(name, uvs, faces):
        with open(name, "w") as f:
            for p in gv:
                f.write("v %.17g %.17g %.17g\n" % p)
            for t in uvs:
                f.write("vt %.17g %.17g\n" % t)
            for a, b, c in faces:
                f.write("f %d/%d %d/%d %d/%d\n" % (a + 1, a + 1, b + 1, b + 1, c + 1, c + 1))
    write_ref("bad/reference_other_faces.obj", uv, gf[:-1])
    collapsed = list(uv)
    a, b, c = gf[0]
    collapsed[c] = ((collapsed[a][0] + collapsed[b][0]) / 2, (collapsed[a][1] + collapsed[b][1]) / 2)
    write_ref("bad/reference_zero_area_uv.obj", collapsed, gf)
    write_obj("bad/reference_no_vt.obj", gv, gf)
    # metric files for tetrahedron.obj (4 vertices, 4 faces, 6 edges)
    edges = sorted({tuple(sorted((t[i], t[(i + 1) % 3]))) for t in TET_F for i in range(3)})
    def write_metric(name, header, rows):
        with open(name, "w") as f:
            f.write(header)
            for r in rows:
                f.write("%d %d %s\n" % r)
    hdr = "# bdflat metric vertices 4 faces 4 edges 6\n"
    good = [(a, b, "1") for a, b in edges]
    write_metric("bad/metric_wrong_counts.txt", "# bdflat metric vertices 5 faces 4 edges 6\n", good)
    write_metric("bad/metric_not_an_edge.txt", hdr, good[:5] + [(0, 0, "1")])
    write_metric("bad/metric_triangle_inequality.txt", hdr, [(a, b, "100" if i == 0 else "1")
                                                            for i, (a, b) in enumerate(edges)])
    write_metric("bad/metric_negative.txt", hdr, good[:5] + [(edges[5][0], edges[5][1], "-1")])
    write_metric("bad/metric_missing_edge.txt", hdr, good[:5])
    # CBF problems
    with open("bad/cbf_unknown_section.cbf", "w") as f:
        f.write("VER\n3\n\nOBJSENSE\nMIN\n\nVAR\n1 1\nF 1\n\nBOGUS\n1\n")
    with open("bad/cbf_cone_sizes.cbf", "w") as f:
        f.write("VER\n3\n\nOBJSENSE\nMIN\n\nVAR\n3 1\nF 3\n\nCON\n3 1\nQ 2\n")
    with open("bad/cbf_index_out_of_range.cbf", "w") as f:
        f.write("VER\n3\n\nOBJSENSE\nMIN\n\nVAR\n3 1\nF 3\n\nCON\n3 1\nQ 3\n\nACOORD\n1\n0 7 1.0\n")
    with open("bad/cbf_truncated.cbf", "w") as f:
        f.write("VER\n3\n\nOBJSENSE\nMIN\n\nVAR\n3 1\nF 3\n\nCON\n3 1\nQ 3\n\nACOORD\n3\n0 0 1.0\n")
    with open("bad/cbf_binary_garbage.cbf", "wb") as f:
        f.write(bytes(random.randrange(256) for _ in range(300)))


if __name__ == "__main__":
    main()
    write_more_bad_inputs()
