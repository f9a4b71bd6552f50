#!/usr/bin/env python3
"""Draw one frame's mouth with dvm-track's fit and the landmark detector's points, to judge
which one is right where they disagree (python3 standard library + ffmpeg only).

    python3 bench/landmarks/draw.py CLIP FRAME OUT.png [--work DIR] [--scale 6]

Reads NAME.track.csv, NAME.landmarks.csv and, if there, NAME.overlay.mp4 from the work dir
that compare.py filled (run it with --overlays to get the dvm-track overlay videos).
OUT.png: the mouth region enlarged (nearest neighbour) in three panels: plain (with a ruler:
a white tick every 5 px, long every 10) | dvm-track's
own overlay (its fitted template as `dvm track --overlay` draws it: outer green, inner
yellow, corners magenta; plain again when no overlay video exists) | the landmarks:
outer lip points 48-59 green, inner 60-67 cyan, the 62-66 opening yellow, and dvm-track's
numbers in red: corners (centre +- width/2 along its angle), outer midpoints (centre + upper /
- lower along the normal) and a bar of length `opening` 1 px right of the centre.
"""

import argparse
import csv
import math
import os
import subprocess
import sys


def fail(msg):
    sys.stderr.write(f"draw.py: {msg}\n")
    sys.exit(1)


def row_of(path, frame):
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if int(row["frame"]) == frame:
                return row
    fail(f"{path}: no frame {frame}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("clip")
    ap.add_argument("frame", type=int)
    ap.add_argument("out")
    ap.add_argument("--work", default="/tmp/dvm-landmarks")
    ap.add_argument("--scale", type=int, default=6)
    ap.add_argument("--half", type=int, default=0, help="half-width of the crop, px (default 1.2 x width)")
    a = ap.parse_args()

    size = subprocess.run(["ffprobe", "-v", "error", "-select_streams", "v:0", "-show_entries",
                           "stream=width,height", "-of", "csv=s=x:p=0", a.clip],
                          capture_output=True, text=True).stdout.strip().splitlines()
    if not size:
        fail(f"{a.clip}: no video stream")
    W, H = map(int, size[0].split("x"))
    def grab(video):
        raw = subprocess.run(["ffmpeg", "-v", "error", "-i", video, "-vf",
                              f"select=eq(n\\,{a.frame})", "-vsync", "0", "-frames:v", "1",
                              "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{W}x{H}", "-"],
                             capture_output=True).stdout
        if len(raw) != W * H * 3:
            fail(f"{video}: could not read frame {a.frame}")
        return raw

    raw = grab(a.clip)
    name = os.path.splitext(os.path.basename(a.clip))[0]
    ov_path = os.path.join(a.work, name + ".overlay.mp4")
    ov = grab(ov_path) if os.path.isfile(ov_path) else raw
    t = row_of(os.path.join(a.work, name + ".track.csv"), a.frame)
    lm = row_of(os.path.join(a.work, name + ".landmarks.csv"), a.frame)
    pts = {}
    if lm["status"] == "ok":
        pts = {i: (float(lm[f"p{i}_x"]), float(lm[f"p{i}_y"])) for i in range(48, 68)}
    tr_ok = t["status"] == "ok"
    cx, cy = float(t["centre_x_px"] or 0), float(t["centre_y_px"] or 0)
    if not tr_ok and pts:
        cx, cy = pts[51][0] * 0.5 + pts[57][0] * 0.5, pts[51][1] * 0.5 + pts[57][1] * 0.5
    width = float(t["width"] or 0) if tr_ok else 40.0
    half = a.half or max(20, int(width * 1.2))
    x0, y0 = int(cx) - half, int(cy) - int(half * 0.8)
    cw, ch = 2 * half, int(1.6 * half)
    s = a.scale
    OW, OH = cw * s, ch * s
    img = bytearray(OW * OH * 3 * 3)  # three panels side by side
    stride = 3 * OW * 3
    for y in range(OH):
        sy = min(H - 1, max(0, y0 + y // s))
        for x in range(OW):
            sx = min(W - 1, max(0, x0 + x // s))
            p = (sy * W + sx) * 3
            for panel, src in ((0, raw), (1, ov), (2, raw)):
                q = y * stride + (panel * OW + x) * 3
                img[q:q + 3] = src[p:p + 3]

    # a ruler on the plain panel: a white tick every 5 source px along the top and left edges
    # (long every 10), to read sizes off the picture
    for k in range(0, max(cw, ch) + 1, 5):
        ln = 3 * s if k % 10 == 0 else int(1.5 * s)
        for e in range(ln):
            for (x, y) in ((k * s, e), (e, k * s)):
                if 0 <= x < OW and 0 <= y < OH:
                    img[y * stride + x * 3:y * stride + x * 3 + 3] = b"\xff\xff\xff"

    def put(x, y, col):
        xi, yi = int(round(x)), int(round(y))
        if 0 <= xi < OW and 0 <= yi < OH:
            q = yi * stride + (2 * OW + xi) * 3
            img[q:q + 3] = bytes(col)

    def to_px(p):  # image px (pixel centres at +0.5) -> panel coordinates
        return ((p[0] - x0 + 0.5) * s - 0.5, (p[1] - y0 + 0.5) * s - 0.5)

    def line(p, q, col):
        (ax, ay), (bx, by) = to_px(p), to_px(q)
        n = int(max(abs(bx - ax), abs(by - ay))) + 1
        for i in range(n + 1):
            put(ax + (bx - ax) * i / n, ay + (by - ay) * i / n, col)

    def dot(p, col, r=2):
        x, y = to_px(p)
        for dy in range(-r, r + 1):
            for dx in range(-r, r + 1):
                put(x + dx, y + dy, col)

    red, green, cyan, yellow = (255, 40, 40), (40, 255, 40), (40, 230, 255), (255, 255, 0)
    if pts:
        outer = list(range(48, 60)) + [48]
        inner = list(range(60, 68)) + [60]
        for i, j in zip(outer, outer[1:]):
            line(pts[i], pts[j], green)
        for i, j in zip(inner, inner[1:]):
            line(pts[i], pts[j], cyan)
        line(pts[62], pts[66], yellow)
        for i in range(48, 68):
            dot(pts[i], green if i < 60 else cyan, 1)
    if tr_ok:
        ang = float(t["angle_rad"])
        ux, uy = math.cos(ang), math.sin(ang)
        nx, ny = math.sin(ang), -math.cos(ang)
        if ny > 0:
            nx, ny = -nx, -ny
        c = (cx, cy)
        l = (cx - ux * width / 2, cy - uy * width / 2)
        r = (cx + ux * width / 2, cy + uy * width / 2)
        up = (cx + nx * float(t["upper"]), cy + ny * float(t["upper"]))
        lo = (cx - nx * float(t["lower"]), cy - ny * float(t["lower"]))
        op = float(t["opening"])
        line(l, r, red)
        line(l, up, red); line(up, r, red); line(l, lo, red); line(lo, r, red)
        ox = (cx + ux * 1.0, cy + uy * 1.0)  # 1 px right of centre, not to hide the yellow bar
        for k in (0.0, 0.3):
            line((ox[0] + ux * k + nx * op / 2, ox[1] + uy * k + ny * op / 2),
                 (ox[0] + ux * k - nx * op / 2, ox[1] + uy * k - ny * op / 2), red)
        for p in (l, r, up, lo):
            dot(p, red, 2)
    enc = subprocess.run(["ffmpeg", "-v", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24",
                          "-s", f"{3 * OW}x{OH}", "-i", "-", a.out], input=bytes(img))
    if enc.returncode != 0:
        fail(f"{a.out}: ffmpeg could not write the PNG")
    print(f"{a.out}: frame {a.frame} dvm width {t['width']} opening {t['opening']} ({t['status']}); "
          f"landmarks width {lm['width']} opening {lm['opening']} ({lm['status']})")


if __name__ == "__main__":
    main()
