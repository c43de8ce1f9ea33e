"""Draws the pages dumped by export_paper_model.py --dump-geometry as one PNG (faces grey, tabs
blue, tabs found over a face red, the printable area's border black), so the overlap count can be
checked by eye. Only numpy and the standard library (Debian's /usr/bin/python3).

    /usr/bin/python3 bench/blender/plot_pages.py GEOMETRY.json OUT.png [PX_PER_MM]
"""
import json
import struct
import sys
import zlib

import numpy as np


def fill(img, poly, colour, k, alpha=1.0):
    """Fills a convex or simple polygon (mm) into img (rows top down) with even-odd sampling."""
    h = img.shape[0]
    xs = [p[0] * k for p in poly]
    ys = [h - p[1] * k for p in poly]
    x0, x1 = max(int(min(xs)), 0), min(int(max(xs)) + 1, img.shape[1])
    y0, y1 = max(int(min(ys)), 0), min(int(max(ys)) + 1, h)
    if x0 >= x1 or y0 >= y1:
        return
    gx, gy = np.meshgrid(np.arange(x0, x1) + 0.5, np.arange(y0, y1) + 0.5)
    inside = np.zeros(gx.shape, dtype=bool)
    n = len(poly)
    for i in range(n):
        xa, ya, xb, yb = xs[i], ys[i], xs[(i + 1) % n], ys[(i + 1) % n]
        if ya == yb:
            continue
        crosses = ((ya > gy) != (yb > gy)) & (gx < (xb - xa) * (gy - ya) / (yb - ya) + xa)
        inside ^= crosses
    region = img[y0:y1, x0:x1]
    region[inside] = (1 - alpha) * region[inside] + alpha * np.array(colour, dtype=float)


def write_png(path, img):
    data = np.clip(img * 255, 0, 255).astype(np.uint8)
    raw = b"".join(b"\x00" + data[y].tobytes() for y in range(data.shape[0]))
    def chunk(tag, body):
        return struct.pack(">I", len(body)) + tag + body + struct.pack(">I", zlib.crc32(tag + body))
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", data.shape[1], data.shape[0], 8, 2, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(raw, 6)))
        f.write(chunk(b"IEND", b""))


def main():
    data = json.load(open(sys.argv[1], encoding="utf-8"))
    k = float(sys.argv[3]) if len(sys.argv) > 3 else 2.0
    w, h = data["page_mm"]
    m = data["margin_mm"]
    pw, ph = int((w - 2 * m) * k) + 2, int((h - 2 * m) * k) + 2
    pages = data["pages"]
    img = np.ones((ph, (pw + 10) * len(pages), 3))
    for i, page in enumerate(pages):
        sub = img[:, i * (pw + 10):i * (pw + 10) + pw]
        sub[0, :] = sub[-1, :] = sub[:, 0] = sub[:, -1] = 0.0
        for tri in page["faces"]:
            fill(sub, tri, (0.8, 0.8, 0.8), k)
        for tab, over in zip(page["tabs"], page["tab_over"]):
            fill(sub, tab, (0.9, 0.1, 0.1) if over else (0.2, 0.4, 0.9), k, 0.6)
        print(f"page {i + 1}: {sum(page['tab_over'])} of {len(page['tabs'])} tabs over a face")
    write_png(sys.argv[2], img)


main()
