#!/usr/bin/python3
"""Draws the example's logo mask: the letters "PSPH" (paintsph) in a bold sans-serif face, black on
white, as an 8-bit greyscale PNG cropped to the ink with a small margin. The scene cuts the image
into letters at the empty columns between them, so the letters must not touch.

Needs matplotlib (Debian: python3-matplotlib) for its text rendering; run with /usr/bin/python3:
    /usr/bin/python3 make_logo.py [logo.png]
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

TEXT = "PSPH"
HEIGHT_PX = 96  # cap height of the rendered letters, pixels (the scene resamples, so this is detail only)
MARGIN = 4  # white pixels around the ink


def render(text):
    dpi = 100
    fig = plt.figure(figsize=(8, 2), dpi=dpi)
    fig.patch.set_facecolor("white")
    # Letter spacing via separate glyphs, so every letter stays its own body of paint.
    x = 0.04
    for ch in text:
        t = fig.text(x, 0.15, ch, fontsize=110, fontweight="bold", family="DejaVu Sans", color="black")
        fig.canvas.draw()
        bb = t.get_window_extent()
        x += bb.width / (8 * dpi) + 0.035
    fig.canvas.draw()
    rgba = np.asarray(fig.canvas.buffer_rgba())
    plt.close(fig)
    grey = rgba[..., :3].mean(axis=2)
    ink = grey < 128
    rows = np.where(ink.any(axis=1))[0]
    cols = np.where(ink.any(axis=0))[0]
    crop = grey[rows[0] - MARGIN : rows[-1] + 1 + MARGIN, cols[0] - MARGIN : cols[-1] + 1 + MARGIN]
    # Scale to the wanted cap height (nearest neighbour keeps the edges crisp enough for a mask).
    scale = HEIGHT_PX / (rows[-1] - rows[0] + 1)
    h = int(round(crop.shape[0] * scale))
    w = int(round(crop.shape[1] * scale))
    yi = np.minimum((np.arange(h) / scale).astype(int), crop.shape[0] - 1)
    xi = np.minimum((np.arange(w) / scale).astype(int), crop.shape[1] - 1)
    return crop[yi][:, xi]


def main(path):
    img = render(TEXT)
    # Check that the letters are separated by empty columns.
    ink_cols = (img < 128).any(axis=0)
    runs = int(np.sum(ink_cols[1:] & ~ink_cols[:-1]) + (1 if ink_cols[0] else 0))
    if runs != len(TEXT):
        raise SystemExit(f"{runs} column runs of ink, expected {len(TEXT)}: letters touch")
    plt.imsave(path, img.astype(np.uint8), cmap="gray", vmin=0, vmax=255)
    print(f"wrote {path}: {img.shape[1]} x {img.shape[0]} pixels, {runs} letters")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "logo.png")
