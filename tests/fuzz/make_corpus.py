#!/usr/bin/env python3
"""Writes the committed seed corpus of the file-reader fuzz targets: tests/fuzz/corpus/<target>/, a few valid
files and a few broken ones each (the scene corpus is kept as found by the fuzzer). Run from anywhere; the files
are committed, so this is only needed to change them. Standard library only."""
import math
import os
import struct
import zlib

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")


def put(target, name, data):
    d = os.path.join(root, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


# ---- PNG ----
def chunk(kind, data, good_crc=True):
    crc = zlib.crc32(kind + data) ^ (0 if good_crc else 1)
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc)


SIG = b"\x89PNG\r\n\x1a\n"


def png(w, h, depth, colour, rows, interlace=0, extra=b""):
    ihdr = struct.pack(">IIBBBBB", w, h, depth, colour, 0, 0, interlace)
    raw = b"".join(b"\x00" + r for r in rows)
    return SIG + chunk(b"IHDR", ihdr) + extra + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


rgba = png(4, 4, 8, 6, [bytes([x * 60, y * 60, 0, 255 if (x + y) % 2 else 0] * 1)[:4] * 1 + bytes(12) for y in range(4) for x in [0]])
gray1 = png(9, 3, 1, 0, [b"\xaa\x80", b"\x55\x00", b"\xff\x80"])
palette = png(3, 2, 8, 3, [b"\x00\x01\x02", b"\x02\x01\x00"], extra=chunk(b"PLTE", b"\x00\x00\x00\xff\xff\xff\x80\x80\x80") +
              chunk(b"tRNS", b"\x00\xff"))
gray16 = png(2, 2, 16, 0, [b"\x00\x00\xff\xff", b"\x80\x00\x12\x34"])
gray_alpha = png(2, 1, 8, 4, [b"\x10\xff\xf0\x00"])
interlaced = png(5, 5, 8, 2, [bytes(range(15))] * 5, interlace=1)
valid = {"rgba_4x4.png": rgba, "gray_1bit.png": gray1, "palette_trns.png": palette, "gray_16bit.png": gray16,
         "gray_alpha.png": gray_alpha}
broken = {
    "cut.png": rgba[:40],
    "bad_crc.png": SIG + chunk(b"IHDR", struct.pack(">IIBBBBB", 4, 4, 8, 6, 0, 0, 0), False) + chunk(b"IEND", b""),
    # header claims beyond io::max_png_pixels
    "huge_60000.png": SIG + chunk(b"IHDR", struct.pack(">IIBBBBB", 60000, 60000, 8, 6, 0, 0, 0)) +
    chunk(b"IDAT", b"\x78\x9c\x03\x00") + chunk(b"IEND", b""),
    # regression: 16000 x 16000 in a tiny file allocated 1 GiB before libpng found the data missing
    "claims_16000.png": SIG + chunk(b"IHDR", struct.pack(">IIBBBBB", 16000, 16000, 8, 6, 0, 0, 0)) +
    chunk(b"IDAT", b"\x78\x9c\x03\x00") + chunk(b"IEND", b""),
    "zero_width.png": SIG + chunk(b"IHDR", struct.pack(">IIBBBBB", 0, 4, 8, 6, 0, 0, 0)) + chunk(b"IEND", b""),
    "not_png.png": b"GIF89a\x01\x00\x01\x00",
    "interlaced_cut.png": interlaced[:-30],
}
for name, data in {**valid, **broken}.items():
    put("png", name, data)

# image_mask: 5 settings bytes (channel, threshold, layers, pixel size, axes), then the PNG.
put("image_mask", "darkness_rgba.bin", b"\x00\x78\x01\x00\x00" + rgba)
put("image_mask", "alpha_palette.bin", b"\x01\x10\x02\x01\x00" + palette)
put("image_mask", "gray1_layers.bin", b"\x00\x40\x02\x80\x04" + gray1)
put("image_mask", "bad_threshold.bin", b"\x00\xf1\x01\x00\x00" + rgba)
put("image_mask", "bad_layers.bin", b"\x00\x78\xfb\x00\x00" + gray16)
put("image_mask", "zero_axis.bin", b"\x00\x78\x01\x00\x01" + gray_alpha)
put("image_mask", "cut_png.bin", b"\x01\x00\x01\x00\x00" + rgba[:50])


# ---- PLY ----
def ply(header, body=b""):
    return b"ply\nformat binary_little_endian 1.0\n" + header + b"end_header\n" + body


xyz = b"property float x\nproperty float y\nproperty float z\n"
particles = ply(b"element vertex 2\n" + xyz + b"property float vx\nproperty float vy\nproperty float vz\n" +
                b"property float density\nproperty float pressure\nproperty float c0\nproperty ushort material\n" +
                b"property uint id\n",
                struct.pack("<9fHI", 0, 1, 2, 0.1, 0, 0, 1000, 5, 0.5, 0, 7) + struct.pack("<9fHI", 1, 1, 2, 0, -0.2, 0, 998, 1, 0.25, 1, 8))
mesh = ply(b"element vertex 4\n" + xyz + b"property float nx\nproperty float ny\nproperty float nz\n" +
           b"element face 2\nproperty list uchar uint vertex_indices\n",
           b"".join(struct.pack("<6f", *p, 0, 0, 1) for p in [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]) +
           struct.pack("<B3I", 3, 0, 1, 2) + struct.pack("<B3I", 3, 0, 2, 3))
quad = ply(b"comment a quad as one face, with an unused element\nelement vertex 4\n" + xyz +
           b"element face 1\nproperty list uchar int vertex_index\nelement extra 1\nproperty double w\n",
           b"".join(struct.pack("<3f", *p) for p in [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]) +
           struct.pack("<B4i", 4, 0, 1, 2, 3) + struct.pack("<d", 1.5))
doubles = ply(b"element vertex 1\nproperty double x\nproperty double y\nproperty double z\nproperty int c0\n",
              struct.pack("<3di", 0.5, -0.5, 1e-3, 1))
put("ply", "particles_all_fields.ply", particles)
put("ply", "mesh_normals.ply", mesh)
put("ply", "quad_extra_element.ply", quad)
put("ply", "doubles.ply", doubles)
put("ply", "ascii.ply", b"ply\nformat ascii 1.0\nelement vertex 1\n" + xyz + b"end_header\n0 0 0\n")
put("ply", "truncated.ply", particles[:-5])
put("ply", "claims_4e9.ply", ply(b"element vertex 4000000000\n" + xyz, struct.pack("<3f", 0, 0, 0)))
put("ply", "face_index_range.ply", mesh[:-4] + struct.pack("<I", 9))
# regressions: NaN and inf coordinates were read silently; an element without properties and a huge count hung
put("ply", "nan_x.ply", ply(b"element vertex 1\n" + xyz, struct.pack("<3f", math.nan, 0, 0)))
put("ply", "inf_normal.ply", mesh[:mesh.index(b"end_header\n") + 11 + 12] + struct.pack("<f", math.inf) +
    mesh[mesh.index(b"end_header\n") + 11 + 16:])
put("ply", "double_beyond_float.ply", ply(b"element vertex 1\nproperty double x\nproperty double y\nproperty double z\n",
                                          struct.pack("<3d", 1e300, 0, 0)))
# regression found by fuzz_ply: mesh_two_vertex_elements.ply (kept as found; not written here): a second vertex
# element resized the positions and left the first one's normals
put("ply", "empty_rows_1e18.ply", ply(b"element edge 1000000000000000000\nelement vertex 1\n" + xyz, struct.pack("<3f", 0, 0, 0)))

# ---- OBJ ----
put("obj", "cube_normals.obj", b"# a tetrahedron with normals\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n" +
    b"vn 0 0 -1\nvn 0 -1 0\nvn -1 0 0\nvn 1 1 1\nf 1//1 3//3 2//2\nf 1//1 2//2 4//4\nf 2//2 3//3 4//4\n")
put("obj", "polygon_negative.obj", b"v 0 0 0\r\nv 1 0 0\r\nv 1 1 0\r\nv 0 1 0\r\nvt 0 0\r\nf -4/1 -3/1 -2/1 -1/1\r\n")
put("obj", "texture_forms.obj", b"o thing\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1\ns off\n")
put("obj", "short_vertex.obj", b"v 0 0 0\nv 1 0\n")
put("obj", "bad_face.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n")
put("obj", "face_range.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
# regressions: NaN, inf and out-of-float-range coordinates were read silently
put("obj", "nan_vertex.obj", b"v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n")
put("obj", "inf_normal.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 inf\nf 1//1 2//1 3//1\n")
put("obj", "huge_vertex.obj", b"v 0 0 1e39\nv 1 0 0\nv 0 1 1e400\n")
