#!/usr/bin/env python3
"""Compare dvm-track's mouth measurements with an independent 68-point landmark detector.

Issue 5 asks that on real video the tracked mouth "agrees closely with an independent
landmark detector's mouth measurements". This benchmark runs, for every clip of
../shared/media/grid/ and ../shared/media/faces/ (or the clips given on the command line):
  * dvm-track CLIP -o WORK/NAME.track.csv
  * ffmpeg -i CLIP -f rawvideo -pix_fmt rgb24 - | node landmarks.js --size WxH
    (face-api's SSD face detector + 68-point landmark net, weights from the npm package)
and prints per clip: frames, frames where both are ok, Pearson r, mean absolute difference
and mean signed difference (dvm - landmarks) of `width` and `opening` in px, and the frames
each one lost; then the mean over the GRID clips, the faces clips and all clips.

Run (python3 standard library only; Node 20 + npm, ffmpeg/ffprobe on PATH):
    cd bench/landmarks && npm ci            # node_modules/ is git-ignored; pinned in package-lock.json
    python3 bench/landmarks/compare.py      # all GRID + faces clips, ~1300 frames, ~10 min on one core
    python3 bench/landmarks/compare.py --work /tmp/lm CLIP.mpg ...
Options: --track-args '…' (passed to dvm-track, e.g. '--corners visible'), --work DIR (default /tmp/dvm-landmarks; CSVs are kept there and a landmark CSV
newer than its clip and landmarks.js is reused), --media DIR (default ../shared/media beside
the checkout, or $DVM_SHARED_MEDIA), --fresh (recompute landmarks), --worst N (list the N
frames of each clip where `opening` disagrees most), --overlays (keep dvm-track's overlay
videos in the work dir; `draw.py CLIP FRAME OUT.png --work DIR` then draws a frame three ways),
--crops N (also track each clip cut 6 px smaller N ways, up to 8, and print the opening r's
spread: a crop moves the face box and so the tracker's start, and on the faces clips one
start's r can be 0.7 from another's; judge a change there by the mean over the crops, and
by the frames lost over them, which that r leaves out; its `self` column is the tracker's
opening r on each crop against its own uncropped track: GRID 0.88-0.98, the faces 0.67 and
0.77, where the net agrees with itself at 0.95 on a crop of each, so the faces' spread is
the tracker's).
The tracker is $DVM_TRACK, else /tmp/dvm-track-snapshot, else build/release/bin/dvm-track
(or build/bin/dvm-track) of this checkout. The landmark net runs ~2.5 frames/s on the tfjs
WASM backend on one core (`landmarks.js --backend cpu` gives the same numbers at ~0.1 frames/s).

Columns: w_/o_/u_/l_ = width/opening/upper/lower; _dvm/_lm = mean over frames both ok;
sd = std of the landmark series (how much there is to correlate: GRID widths barely move,
so w_r is small even when both are good); r, mad (mean |dvm - lm|), bias (mean dvm - lm);
upper and lower get r and bias only; lag = frame shift that raises
the opening r by > 0.01 (0 = both number frames alike). Reading them: the landmark net is not
truth either; it reads about 2-4 px of opening on closed GRID lips and can put the upper lip
on a moustache. Against a known truth (calibrate.py: rendered mouths on a face photograph) it
reads 40-60 px mouths ~2.5 px narrower and ~2.5 px more open than they are. Judge a
disagreement by eye with draw.py.
"""

import argparse
import csv
import math
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))


def fail(msg):
    sys.stderr.write(f"compare.py: {msg}\n")
    sys.exit(1)


def first_executable(cands):
    """The first of `cands` (None entries skipped) that is an executable file, else None."""
    for c in cands:
        if c and os.path.isfile(c) and os.access(c, os.X_OK):
            return c
    return None


def find_tracker():
    tracker = first_executable([os.environ.get("DVM_TRACK"), "/tmp/dvm-track-snapshot",
                                os.path.join(REPO, "build", "release", "bin", "dvm-track"),
                                os.path.join(REPO, "build", "bin", "dvm-track")])
    if not tracker:
        fail("no dvm-track found: set DVM_TRACK to a dvm-track binary")
    return tracker


def require_detector():
    """ffmpeg, ffprobe and node on PATH, and the landmark net installed (npm ci)."""
    for tool in ("ffmpeg", "ffprobe", "node"):
        if not shutil.which(tool):
            fail(f"{tool} not found on PATH")
    if not os.path.isdir(os.path.join(HERE, "node_modules", "@vladmandic", "face-api")):
        fail(f"landmark detector not installed: run 'npm ci' in {HERE}")


def landmarks_current(lcsv, clip):
    """Whether the landmark CSV exists and is newer than its clip and landmarks.js."""
    return (os.path.isfile(lcsv) and
            os.path.getmtime(lcsv) >= os.path.getmtime(os.path.join(HERE, "landmarks.js")) and
            os.path.getmtime(lcsv) >= os.path.getmtime(clip))


def find_media(arg):
    cands = [arg, os.environ.get("DVM_SHARED_MEDIA"),
             os.path.join(os.path.dirname(REPO), "shared", "media")]
    for c in cands:
        if c and os.path.isdir(c):
            return c
    fail("no media folder: pass --media DIR (the shared/media folder with grid/ and faces/)")


def probe_size(clip):
    out = subprocess.run(["ffprobe", "-v", "error", "-select_streams", "v:0", "-show_entries",
                          "stream=width,height", "-of", "csv=s=x:p=0", clip],
                         capture_output=True, text=True)
    size = out.stdout.strip().splitlines()[0] if out.stdout.strip() else ""
    if out.returncode != 0 or "x" not in size:
        fail(f"{clip}: ffprobe found no video stream ({out.stderr.strip()})")
    return size


def run_landmarks(clip, out_csv):
    size = probe_size(clip)
    ff = subprocess.Popen(["ffmpeg", "-v", "error", "-i", clip, "-f", "rawvideo",
                           "-pix_fmt", "rgb24", "-"], stdout=subprocess.PIPE)
    node = subprocess.run(["node", os.path.join(HERE, "landmarks.js"), "--size", size,
                           "-o", out_csv], stdin=ff.stdout)
    ff.stdout.close()
    ff.wait()
    if ff.returncode != 0 or node.returncode != 0:
        fail(f"{clip}: landmark run failed (ffmpeg {ff.returncode}, node {node.returncode})")


def read_csv(path, cols):
    """frame -> dict of cols (floats) or None when the row's status is lost."""
    rows = {}
    with open(path, newline="") as f:
        r = csv.DictReader(f)
        missing = [c for c in ["frame", "status"] + cols if c not in (r.fieldnames or [])]
        if missing:
            fail(f"{path}: missing columns {missing}")
        for i, row in enumerate(r, start=2):
            try:
                fr = int(row["frame"])
                rows[fr] = None if row["status"] != "ok" else {c: float(row[c]) for c in cols}
            except ValueError as e:
                fail(f"{path}: line {i}: {e}")
    return rows


def pearson(a, b):
    n = len(a)
    if n < 3:
        return float("nan")
    ma, mb = sum(a) / n, sum(b) / n
    sab = sum((x - ma) * (y - mb) for x, y in zip(a, b))
    saa = sum((x - ma) ** 2 for x in a)
    sbb = sum((y - mb) ** 2 for y in b)
    if saa <= 0 or sbb <= 0:
        return float("nan")
    return sab / math.sqrt(saa * sbb)


def stats(track, lm):
    frames = sorted(set(track) | set(lm))
    both = [f for f in frames if track.get(f) and lm.get(f)]
    res = {"frames_dvm": len(track), "frames_lm": len(lm), "both": len(both),
           "lost_dvm": sum(1 for f in frames if not track.get(f)),
           "lost_lm": sum(1 for f in frames if not lm.get(f))}
    for p in PARAMS:
        a = [track[f][p] for f in both]
        b = [lm[f][p] for f in both]
        d = [x - y for x, y in zip(a, b)]
        n = max(1, len(d))
        res[p + "_r"] = pearson(a, b)
        res[p + "_mad"] = sum(abs(x) for x in d) / n
        res[p + "_bias"] = sum(d) / n
        res[p + "_dvm"] = sum(a) / n
        res[p + "_lm"] = sum(b) / n
    for p in PARAMS:
        b = [lm[f][p] for f in both]
        n = max(1, len(b))
        mb = sum(b) / n
        res[p + "_sd"] = math.sqrt(sum((y - mb) ** 2 for y in b) / n)
    # frame lag (dvm frame f against landmark frame f+lag) with the best opening correlation:
    # 0 when both number the frames alike
    # (a shift is reported only when it raises r by more than 0.01 over no shift)
    best = (res["opening_r"] if not math.isnan(res["opening_r"]) else -2.0, 0)
    for lag in (-3, -2, -1, 1, 2, 3):
        pairs = [(track[f]["opening"], lm[f + lag]["opening"]) for f in both
                 if lm.get(f + lag)]
        r = pearson([x for x, _ in pairs], [y for _, y in pairs])
        if not math.isnan(r) and r > best[0] + 0.01:
            best = (r, lag)
    res["lag"] = best[1]
    res["worst"] = sorted(both, key=lambda f: -abs(track[f]["opening"] - lm[f]["opening"]))
    res["diffs"] = {f: (track[f]["opening"], lm[f]["opening"], track[f]["width"], lm[f]["width"])
                    for f in both}
    return res


# SPEC §1's four: upper and lower are the outer midpoints' distances above and below the
# corner line, as landmarks.js measures them from points 51, 57 and the corners 48, 54.
PARAMS = ("width", "opening", "upper", "lower")

COLS = [("frames", 7, None), ("both", 5, None), ("w_dvm", 6, 1), ("w_lm", 6, 1),
        ("w_sd", 5, 2), ("w_r", 6, 3), ("w_mad", 6, 2), ("w_bias", 7, 2), ("o_dvm", 6, 2),
        ("o_lm", 6, 2), ("o_sd", 5, 2), ("o_r", 6, 3), ("o_mad", 6, 2), ("o_bias", 7, 2),
        ("u_r", 6, 3), ("u_bias", 7, 2), ("l_r", 6, 3), ("l_bias", 7, 2), ("lag", 4, None),
        ("lost_dvm", 8, None), ("lost_lm", 7, None)]


def row_values(s):
    return [s["frames_dvm"] if s["frames_dvm"] == s["frames_lm"]
            else f"{s['frames_dvm']}/{s['frames_lm']}",
            s["both"], s["width_dvm"], s["width_lm"], s["width_sd"], s["width_r"],
            s["width_mad"], s["width_bias"], s["opening_dvm"], s["opening_lm"], s["opening_sd"],
            s["opening_r"], s["opening_mad"], s["opening_bias"], s["upper_r"], s["upper_bias"],
            s["lower_r"], s["lower_bias"], s["lag"], s["lost_dvm"],
            s["lost_lm"]]


def fmt_row(name, vals):
    out = [f"{name:<22}"]
    for (_, w, prec), v in zip(COLS, vals):
        if prec is not None and isinstance(v, float):
            out.append(f"{v:>{w}.{prec}f}")
        else:
            out.append(f"{v!s:>{w}}")
    return " ".join(out)


def mean_row(items):
    keys = ["width_dvm", "width_lm", "width_sd", "width_r", "width_mad", "width_bias",
            "opening_dvm", "opening_lm", "opening_sd", "opening_r", "opening_mad", "opening_bias",
            "upper_r", "upper_bias", "lower_r", "lower_bias"]
    m = {}
    for k in keys:
        v = [s[k] for s in items if not math.isnan(s[k])]
        m[k] = sum(v) / len(v) if v else float("nan")
    m["frames_dvm"] = m["frames_lm"] = sum(s["frames_dvm"] for s in items)
    m["both"] = sum(s["both"] for s in items)
    m["lost_dvm"] = sum(s["lost_dvm"] for s in items)
    m["lost_lm"] = sum(s["lost_lm"] for s in items)
    m["lag"] = ""
    return m


# Where the clip is cut 6 px narrower and shorter (left, top), for --crops: even offsets,
# so that 4:2:0 chroma moves with the picture (ffmpeg's crop rounds odd ones down). A crop
# moves the face detector's box by a px or two, and so the tracker's start: on the faces
# clips the opening's r moves by up to 0.7 with it, so one clip's r at one start says little.
CROPS = ((0, 0), (2, 0), (0, 2), (2, 2), (4, 0), (0, 4), (4, 2), (2, 4))


def print_crops(clips, tracker, a):
    """Tracks each clip cropped a few ways (re-encoded, H.264 CRF 12) and prints the opening's
    and width's r against the uncropped clip's landmarks (measures that a crop does not move)."""
    print(f"\nthe clips cropped {a.crops} ways (6 px narrower and shorter, at CROPS' offsets): "
          "opening r each, then mean and min; width r mean; frames dvm-track lost over the crops "
          "(r is over the frames both tracked); self = dvm-track's opening r on each crop against "
          "its own on the uncropped clip, mean (no landmarks: how far a crop alone moves the track)")
    means = {"GRID": [], "faces": []}
    for clip in clips:
        name = os.path.splitext(os.path.basename(clip))[0]
        lm = read_csv(os.path.join(a.work, name + ".landmarks.csv"), list(PARAMS))
        uncropped = read_csv(os.path.join(a.work, name + ".track.csv"), list(PARAMS))
        opening, width, lost, self_r = [], [], 0, []
        for dx, dy in CROPS[:a.crops]:
            cropped = os.path.join(a.work, f"{name}.crop{dx}{dy}.mp4")
            if not os.path.isfile(cropped) or os.path.getmtime(cropped) < os.path.getmtime(clip):
                r = subprocess.run(["ffmpeg", "-nostdin", "-v", "error", "-y", "-i", clip, "-vf",
                                    f"crop=iw-6:ih-6:{dx}:{dy}", "-c:v", "libx264", "-crf", "12", "-an",
                                    cropped], capture_output=True, text=True)
                if r.returncode != 0:
                    fail(f"{clip}: ffmpeg could not crop it: {r.stderr.strip()}")
            tcsv = os.path.join(a.work, f"{name}.crop{dx}{dy}.track.csv")
            t = subprocess.run([tracker, cropped, "-o", tcsv] + a.track_args.split(), capture_output=True, text=True)
            if t.returncode != 0:
                fail(f"{cropped}: dvm-track failed: {t.stderr.strip()}")
            track = read_csv(tcsv, list(PARAMS))
            st = stats(track, lm)
            self_r.append(stats(track, uncropped)["opening_r"])
            opening.append(st["opening_r"])
            width.append(st["width_r"])
            lost += st["lost_dvm"]
        mean_o = sum(opening) / len(opening)
        means["GRID" if clip.endswith(".mpg") else "faces"].append(mean_o)
        print(f"{name:<22} " + " ".join(f"{x:6.3f}" for x in opening) +
              f" | mean {mean_o:6.3f} min {min(opening):6.3f} | width {sum(width) / len(width):6.3f}"
              f" | lost {lost} | self {sum(self_r) / len(self_r):6.3f}")
    for group, values in means.items():
        if values:
            print(f"{'mean ' + group:<22} opening r over the crops {sum(values) / len(values):6.3f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("clips", nargs="*")
    ap.add_argument("--work", default="/tmp/dvm-landmarks")
    ap.add_argument("--media")
    ap.add_argument("--fresh", action="store_true")
    ap.add_argument("--worst", type=int, default=0)
    ap.add_argument("--track-args", default="",
                    help="extra dvm-track arguments, e.g. '--corners visible'")
    ap.add_argument("--overlays", action="store_true",
                    help="also write WORK/NAME.overlay.mp4 (dvm-track --overlay), for draw.py")
    ap.add_argument("--crops", type=int, default=0,
                    help=f"also track each clip cropped N ways (up to {len(CROPS)}) and print the r's spread")
    a = ap.parse_args()
    if not 0 <= a.crops <= len(CROPS):
        fail(f"--crops must be 0 to {len(CROPS)}")

    require_detector()
    tracker = find_tracker()
    clips = a.clips
    if not clips:
        media = find_media(a.media)
        for sub, ext in (("grid", ".mpg"), ("faces", ".mp4")):
            d = os.path.join(media, sub)
            if os.path.isdir(d):
                clips += [os.path.join(d, f) for f in sorted(os.listdir(d)) if f.endswith(ext)]
        if not clips:
            fail(f"{media}: no clips in grid/ or faces/")
    for clip in clips:
        if not os.path.isfile(clip):
            fail(f"{clip}: no such file")
    os.makedirs(a.work, exist_ok=True)
    print(f"tracker: {tracker}")
    print(f"detector: @vladmandic/face-api SSD MobileNet v1 + 68-point landmarks (tfjs wasm)")
    print(f"work dir: {a.work}   diff = dvm - landmarks, px; r = Pearson over frames both ok\n")

    results = []
    for clip in clips:
        name = os.path.splitext(os.path.basename(clip))[0]
        tcsv = os.path.join(a.work, name + ".track.csv")
        lcsv = os.path.join(a.work, name + ".landmarks.csv")
        cmd = [tracker, clip, "-o", tcsv] + a.track_args.split()
        if a.overlays:
            cmd += ["--overlay", os.path.join(a.work, name + ".overlay.mp4")]
        t = subprocess.run(cmd, capture_output=True, text=True)
        if t.returncode != 0:
            fail(f"{clip}: dvm-track failed: {t.stderr.strip()}")
        if a.fresh or not landmarks_current(lcsv, clip):
            run_landmarks(clip, lcsv)
        cols = list(PARAMS)
        s = stats(read_csv(tcsv, cols), read_csv(lcsv, cols))
        s["name"] = name
        s["grid"] = clip.endswith(".mpg")
        results.append(s)

    print(fmt_row("clip", [h for h, _, _ in COLS]))
    for s in results:
        print(fmt_row(s["name"], row_values(s)))
    groups = [("mean GRID", [s for s in results if s["grid"]]),
              ("mean faces", [s for s in results if not s["grid"]]),
              ("mean all", results)]
    for label, items in groups:
        if items and (len(items) != len(results) or label == "mean all"):
            print(fmt_row(label, row_values(mean_row(items))))
    print("\nw_/o_/u_/l_ = width/opening/upper/lower; _dvm/_lm = mean over frames both ok; "
          "sd = std of the landmark series; r = Pearson; mad = mean |diff|; bias = mean diff;\nlag = frame shift with the "
          "best opening r (0 = frames numbered alike); frames = rows (dvm/landmarks if they differ)")

    if a.crops > 0:
        print_crops(clips, tracker, a)

    if a.worst > 0:
        print(f"\nframes where opening disagrees most (frame: dvm_open lm_open dvm_width lm_width)")
        for s in results:
            items = [f"{f}: {s['diffs'][f][0]:.1f} {s['diffs'][f][1]:.1f} "
                     f"{s['diffs'][f][2]:.1f} {s['diffs'][f][3]:.1f}" for f in s["worst"][:a.worst]]
            print(f"{s['name']:<22} " + " | ".join(items))


if __name__ == "__main__":
    main()
