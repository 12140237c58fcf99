#!/usr/bin/env python3
"""Draws the flower example's seed image (Lee et al. 2013, Figure 7): five rose petals around a yellow
centre, a stem and two leaves, and a pale blue wet wash around the flower head, as an 8-bit RGB PNG.
Standard library only (zlib + struct).

Each colour is one class the scene (shared/scenes/flower.hpp) turns into particles:
  rose   (214,  46,  92)  petals: binder with quinacridone rose, laid wet-in-wet onto the wash
  yellow (245, 190,  20)  centre: binder with cadmium yellow (and a little rose), onto the wash
  green  ( 60, 140,  50)  stem and leaves: binder with ultramarine + cadmium yellow, on dry paper
  blue   (185, 215, 245)  the wash: clear solvent only (it is also laid under every rose and yellow pixel)
  white  (255, 255, 255)  dry paper
Edges are hard (no anti-aliasing) so every pixel is exactly one class.

  python3 make_flower.py [flower_mask.png]
"""
import math
import struct
import sys
import zlib

W = H = 192

ROSE = (214, 46, 92)
YELLOW = (245, 190, 20)
GREEN = (60, 140, 50)
BLUE = (185, 215, 245)
WHITE = (255, 255, 255)

HEAD = (0.50, 0.35)  # flower head centre, image units (x right, y down)


def in_ellipse(x, y, cx, cy, a, b, angle):
    dx, dy = x - cx, y - cy
    c, s = math.cos(angle), math.sin(angle)
    u, v = c * dx + s * dy, -s * dx + c * dy
    return (u / a) ** 2 + (v / b) ** 2 <= 1.0


def in_leaf(x, y, x0, y0, length, width, angle):
    """An almond (two circular arcs) from (x0, y0) along `angle`."""
    dx, dy = x - x0, y - y0
    c, s = math.cos(angle), math.sin(angle)
    u, v = c * dx + s * dy, -s * dx + c * dy
    if u < 0 or u > length:
        return False
    t = u / length
    return abs(v) <= width * 0.5 * math.sin(math.pi * t) ** 0.8


def stem_x(y):
    return 0.50 - 0.05 * math.sin(math.pi * (y - 0.40) / 0.58)


def classify(x, y):
    hx, hy = HEAD
    r = math.hypot(x - hx, y - hy)
    if r <= 0.065:
        return YELLOW
    for k in range(5):
        ang = -math.pi / 2 + 2 * math.pi * k / 5
        px, py = hx + 0.115 * math.cos(ang), hy + 0.115 * math.sin(ang)
        if in_ellipse(x, y, px, py, 0.105, 0.062, ang):
            return ROSE
    if 0.40 <= y <= 0.97 and abs(x - stem_x(y)) <= 0.011:
        return GREEN
    if in_leaf(x, y, stem_x(0.74), 0.74, 0.24, 0.085, -0.45):
        return GREEN
    if in_leaf(x, y, stem_x(0.83), 0.83, 0.22, 0.08, math.pi + 0.5):
        return GREEN
    if r <= 0.27:
        return BLUE
    return WHITE


def main(path):
    rows = []
    for j in range(H):
        row = bytearray([0])  # filter type 0
        for i in range(W):
            row.extend(classify((i + 0.5) / W, (j + 0.5) / H))
        rows.append(bytes(row))
    raw = b"".join(rows)

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "flower_mask.png")
