#!/usr/bin/env python3
"""How closely can dvm-track and the landmark net agree? Both against a known truth.

compare.py measures dvm-track against the 68-point landmark net on real video, where
neither is the truth. This benchmark renders `dvm render` mouths composited onto a face
photograph (facedetect's grace_hopper_512x512.jpg), at GRID-like and faces-like sizes, so
the truth is known, and runs both on each video. Per case it prints three rows: dvm-track
against the truth, the landmark net against the truth, and dvm-track against the landmark
net, as compare.py reads them on real video. The landmark net's own error bounds how
closely the two can agree: a bias it shows here against the truth is its own, and shows up
again in compare.py's dvm - landmarks columns with the opposite sign.

Run (python3 standard library only; Node 20 + npm, ffmpeg/ffprobe on PATH, the facedetect
package for the photograph):
    cd bench/landmarks && npm ci
    python3 bench/landmarks/calibrate.py                 # 4 cases, ~700 frames, ~5 min on one core
    python3 bench/landmarks/calibrate.py --work /tmp/lmc --cases 40:360x288:still:1
Options: --work DIR (default /tmp/dvm-landmarks-calibrate; videos, truths and CSVs are kept
there: a video newer than dvm, and a landmark CSV newer than its video and landmarks.js,
are reused), --cases
MW0:WxH:still|motion:SEED,... , --photo PATH. The tracker is found as compare.py finds it;
dvm (for `dvm render`) is $DVM, else the dvm beside the tracker, else this checkout's.
"""

import argparse
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compare  # noqa: E402  (same folder: the landmark run, CSV reading and statistics)


def fail(msg):
    sys.stderr.write(f"calibrate.py: {msg}\n")
    sys.exit(1)


compare.fail = fail  # compare's helpers report under this script's name

PHOTO = "/usr/share/doc/facedetect/examples/grace_hopper_512x512.jpg"
# Closed (b p m), spread (i), rounded (u o), open (a) and their mixes; ~170 frames at 25 fps.
PINYIN = "ba1 ma3 pi2 fu4 da1 wo3 ni3 la2 qu4 zhi1 bo2 hao3"
DEFAULT_CASES = "40:360x288:still:1,40:360x288:motion:2,40:224x224:motion:3,60:360x288:motion:4"
PAIRS = (("dvm - truth", "track", "truth"), ("lm - truth", "landmarks", "truth"),
         ("dvm - lm", "track", "landmarks"))
COLS = (("w_r", "width_r", 3), ("w_mad", "width_mad", 2), ("w_bias", "width_bias", 2),
        ("o_r", "opening_r", 3), ("o_mad", "opening_mad", 2), ("o_bias", "opening_bias", 2),
        ("u_r", "upper_r", 3), ("u_mad", "upper_mad", 2), ("u_bias", "upper_bias", 2),
        ("l_r", "lower_r", 3), ("l_mad", "lower_mad", 2), ("l_bias", "lower_bias", 2))


def find_dvm(tracker):
    dvm = compare.first_executable([os.environ.get("DVM"), os.path.join(os.path.dirname(tracker), "dvm"),
                                    os.path.join(compare.REPO, "build", "release", "bin", "dvm"),
                                    os.path.join(compare.REPO, "build", "bin", "dvm")])
    if not dvm:
        fail("no dvm found: set DVM to a dvm binary")
    return dvm


def parse_cases(text):
    cases = []
    for item in text.split(","):
        parts = item.strip().split(":")
        try:
            mw0, size, motion, seed = float(parts[0]), parts[1], parts[2], int(parts[3])
            w, h = (int(v) for v in size.split("x"))
        except (IndexError, ValueError):
            fail(f"--cases: '{item}' is not MW0:WxH:still|motion:SEED")
        if motion not in ("still", "motion") or w % 2 or h % 2 or mw0 <= 0:
            fail(f"--cases: '{item}': motion must be still or motion, sizes even, MW0 > 0")
        cases.append({"mw0": mw0, "size": size, "motion": motion == "motion", "seed": seed,
                      "name": f"photo{mw0:g}-{size}-{motion}-s{seed}"})
    return cases


def render(dvm, photo, case, video, truth):
    cmd = [dvm, "render", "--pinyin", PINYIN, "--face", photo, "--mouth-width-px", f"{case['mw0']:g}",
           "--size", case["size"], "--noise", "2", "--blur", "0.6", "--seed", str(case["seed"]),
           "-o", video, "--truth", truth]
    if case["motion"]:
        cmd.append("--motion")
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"{video}: dvm render failed: {r.stderr.strip()}")


def fmt(label, pair, values):
    cells = [f"{label:<26}{pair:<12}"]
    for _, key, prec in COLS:
        cells.append(f"{values[key]:>6.{prec}f}")
    return " ".join(cells)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--work", default="/tmp/dvm-landmarks-calibrate")
    ap.add_argument("--cases", default=DEFAULT_CASES)
    ap.add_argument("--photo", default=PHOTO)
    a = ap.parse_args()

    compare.require_detector()
    if not os.path.isfile(a.photo):
        fail(f"{a.photo}: no face photograph (Debian package facedetect)")
    cases = parse_cases(a.cases)
    tracker = compare.find_tracker()
    dvm = find_dvm(tracker)
    os.makedirs(a.work, exist_ok=True)
    print(f"tracker: {tracker}\nrenderer: {dvm} render onto {a.photo} (noise 2, blur 0.6, H.264 CRF 23)")
    print(f"detector: @vladmandic/face-api SSD MobileNet v1 + 68-point landmarks (tfjs wasm)")
    print(f"work dir: {a.work}   diff = first - second, px; r = Pearson over frames both ok\n")

    results = []
    for case in cases:
        name = case["name"]
        if os.path.abspath(a.photo) != PHOTO:  # another photograph's videos are its own
            name += "-" + os.path.splitext(os.path.basename(a.photo))[0]
        base = os.path.join(a.work, name)
        video, truth = base + ".mp4", base + ".truth.csv"
        tcsv, lcsv = base + ".track.csv", base + ".landmarks.csv"
        # Renders are reproducible from their seeds: redone only for a newer dvm, so that the
        # landmark CSV of an unchanged video is reused.
        if not (os.path.isfile(video) and os.path.isfile(truth) and
                os.path.getmtime(video) >= os.path.getmtime(dvm)):
            render(dvm, a.photo, case, video, truth)
        t = subprocess.run([tracker, video, "-o", tcsv], capture_output=True, text=True)
        if t.returncode != 0:
            fail(f"{video}: dvm-track failed: {t.stderr.strip()}")
        if not compare.landmarks_current(lcsv, video):
            compare.run_landmarks(video, lcsv)
        cols = list(compare.PARAMS)
        series = {"track": compare.read_csv(tcsv, cols), "landmarks": compare.read_csv(lcsv, cols),
                  "truth": compare.read_csv(truth, cols)}
        stats = {pair: compare.stats(series[first], series[second]) for pair, first, second in PAIRS}
        results.append((case, stats))

    print(" ".join([f"{'case':<26}{'pair':<12}"] + [f"{h:>6}" for h, _, _ in COLS]))
    for case, stats in results:
        for k, (pair, _, _) in enumerate(PAIRS):
            label = case["name"] if k == 0 else ""
            print(fmt(label, pair, stats[pair]))
        lost = stats["dvm - truth"]["lost_dvm"], stats["lm - truth"]["lost_dvm"]
        print(f"{'':<26}frames {stats['dvm - truth']['frames_dvm']}, lost: dvm {lost[0]}, landmarks {lost[1]}")
    for pair, _, _ in PAIRS:
        items = [stats[pair] for _, stats in results]
        mean = {key: sum(s[key] for s in items) / len(items) for _, key, _ in COLS}
        print(fmt("mean" if pair == PAIRS[0][0] else "", pair, mean))
    print("\nw_/o_/u_/l_ = width/opening/upper/lower (SPEC §1, px); r = Pearson; mad = mean |diff|; "
          "bias = mean diff.\nA bias of the landmark net against the truth is its own: compare.py's "
          "dvm - landmarks columns carry it with the opposite sign.")


if __name__ == "__main__":
    main()
