#!/usr/bin/env python3
"""Draws the example's seed image: a calligraphic brush stroke (a swelling S-curve) and a dot,
dark ink on white paper, as an 8-bit greyscale PNG. Standard library only (zlib + struct)."""
import math
import struct
import sys
import zlib

W, H = 160, 100


def stroke_darkness(x, y):
    d = 0.0
    # S-curve: centre line x(t), y(t), width swelling in the middle and tapering at both ends.
    best = 1e9
    for k in range(400):
        t = k / 399.0
        cx = 20 + 115 * t
        cy = 50 + 28 * math.sin(2 * math.pi * t) * (1 - 0.3 * t)
        w = 2.0 + 9.0 * math.sin(math.pi * t) ** 0.8
        dist = math.hypot(x - cx, y - cy) - w
        best = min(best, dist)
    if best < 0:
        d = 1.0
    elif best < 1.0:
        d = 1.0 - best
    # A round dot above the curve's end.
    dd = math.hypot(x - 140, y - 18) - 7
    if dd < 0:
        d = 1.0
    elif dd < 1.0:
        d = max(d, 1.0 - dd)
    return d


def main(path):
    rows = []
    for y in range(H):
        row = bytearray([0])  # filter type 0
        for x in range(W):
            row.append(int(round(255 * (1.0 - stroke_darkness(x + 0.5, y + 0.5)))))
        rows.append(bytes(row))
    raw = b"".join(rows)

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, 8, 0, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "stroke.png")
