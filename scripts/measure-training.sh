#!/usr/bin/env bash
# Issue 6 figures on rendered corpora whose reference model is known: trains on the sample
# corpus (videos: tracked and segmented; and the truth tracks and labels given directly)
# and prints the held-out curve RMSE (MW0) of each model against the truth curves of a
# second corpus with other syllables and another seed, and every learned target more than
# 0.03 MW0 off the reference. To tell tracking from segmentation, it also trains on the
# tracked curves with the truth labels, and on the truth curves with the segmenter's labels
# (both from the batch cache). Each target off is listed with its standard error (the
# model's training.target_se_mw), and the count is also given over the targets the corpus
# pins down (standard error at most 0.01 MW0, a third of the tolerance). REF= renders both
# corpora from another reference model (scripts/perturb-model.py makes one). CRF= sets the
# videos' H.264 quality (default 23, dvm render's; 0 is lossless), to tell what the codec
# costs from what the tracker does. Usage:
#   DVM=build/release/bin/dvm scripts/measure-training.sh [OUT_DIR] [SEED]
#   python3 scripts/perturb-model.py samples/corpus/reference_model.json 5 -o /tmp/ref5.json
#   REF=/tmp/ref5.json DVM=build/release/bin/dvm scripts/measure-training.sh out/ref5
#   CRF=0 REF=/tmp/ref5.json DVM=build/release/bin/dvm scripts/measure-training.sh out/ref5-lossless
set -euo pipefail
cd "$(dirname "$0")/.."
dvm=${DVM:-build/release/bin/dvm}
out=${1:-out/measure-training}
seed=${2:-99}
face=/usr/share/doc/facedetect/examples/grace_hopper_512x512.jpg
ref=${REF:-samples/corpus/reference_model.json}
render=(--model "$ref" --face "$face" --size 320x240
        --mouth-width-px 60 --noise 2 --crf "${CRF:-23}")
mkdir -p "$out"
held_list="$out/held_out.txt"
printf '%s\n' a2 o4 e2 yi3 wu2 yu1 er3 bo1 pu1 mi2 fo2 de2 tu1 ni3 lu4 ge1 ke4 he1 \
  ji4 qu1 xi2 zhu1 chi2 shu1 re4 zu3 ce4 sa1 > "$held_list"
rm -rf "$out/train" "$out/held" "$out/cache" "$out/held_rmse.txt"
$dvm render-corpus --syllables samples/corpus/syllables.txt -o "$out/train" "${render[@]}" >/dev/null
$dvm render-corpus --syllables "$held_list" -o "$out/held" --seed "$seed" "${render[@]}" >/dev/null
for d in train held; do
  sed -E 's/^([^#\t]+)\.mp4\t/\1.truth.csv|\1.TextGrid\t/' "$out/$d/manifest.tsv" > "$out/$d/truth.tsv"
done
$dvm batch "$out/train/manifest.tsv" -o "$out/video_model.json" --cache "$out/cache" --jobs 2 >/dev/null
$dvm train "$out/train/truth.tsv" -o "$out/truth_model.json" >/dev/null
# The cache's tracks and segmentations, each paired with the other input's truth.
printf '# tracked curves with the truth labels\n' > "$out/train/tracked_truth_labels.tsv"
printf '# truth curves with the segmented labels\n' > "$out/train/truth_segmented_labels.tsv"
for entry in "$out"/cache/recordings/*/*/entry.json; do
  dir=$(dirname "$entry")
  media=$(grep -o '"media": *"[^"]*"' "$entry" | sed -E 's/.*"([^"]*)"$/\1/')
  name=${media%.mp4}
  pinyin=$(awk -F'\t' -v m="$media" '$1 == m {print $2}' "$out/train/manifest.tsv")
  printf '%s|%s\t%s\n' "$(realpath "$dir/track.csv")" "$name.TextGrid" "$pinyin" >> "$out/train/tracked_truth_labels.tsv"
  printf '%s|%s\t%s\n' "$name.truth.csv" "$(realpath "$dir/labels.TextGrid")" "$pinyin" >> "$out/train/truth_segmented_labels.tsv"
done
$dvm train "$out/train/tracked_truth_labels.tsv" -o "$out/tracked_truth_labels_model.json" >/dev/null
$dvm train "$out/train/truth_segmented_labels.tsv" -o "$out/truth_segmented_labels_model.json" >/dev/null
for name in video truth tracked_truth_labels truth_segmented_labels; do
  rmse=$($dvm eval --model "$out/${name}_model.json" "$out/held/truth.tsv" | awk '$1=="all"{print $NF}')
  echo "$name" "$rmse" >> "$out/held_rmse.txt"
done
video=$(awk '$1=="video"{print $2}' "$out/held_rmse.txt")
truth=$(awk '$1=="truth"{print $2}' "$out/held_rmse.txt")
echo "held-out curve RMSE vs truth, model trained from the videos:        $video MW0 (target <= 0.02)"
echo "held-out curve RMSE vs truth, model trained from truth tracks+labels: $truth MW0 (target <= 0.005)"
if command -v python3 >/dev/null; then
  python3 - "$out" "$ref" <<'PY'
import json, sys
out = sys.argv[1]
ref = json.load(open(sys.argv[2]))
held = dict(line.split() for line in open(f"{out}/held_rmse.txt"))
for name, what in (("video", "tracked and segmented (the videos)"), ("truth", "truth tracks and labels"),
                   ("tracked_truth_labels", "tracked curves, truth labels"),
                   ("truth_segmented_labels", "truth curves, segmented labels")):
    m = json.load(open(f"{out}/{name}_model.json"))
    se = m["training"].get("target_se_mw", {})
    errors = sorted(((abs(m["visemes"][v][p]["target"] - ref["visemes"][v][p]["target"]), v, p,
                      se.get(v, {}).get(p))
                     for v in m["visemes"] for p in m["parameters"]), reverse=True)
    off = [f"{v} {p} {e:.3f} (se {s:.3f})" if s is not None else f"{v} {p} {e:.3f}"
           for e, v, p, s in errors if e > 0.03]
    pinned = [(e, v, p) for e, v, p, s in errors if s is not None and s <= 0.01]
    pinned_off = [f"{v} {p} {e:.3f}" for e, v, p in pinned if e > 0.03]
    c_se = m["training"].get("exponent_c_se")
    c_text = f"{m['exponent_c']:.3f}" + (f" (se {c_se:.3f})" if c_se is not None else "")
    print(f"{what}: held-out RMSE {held[name]} MW0, c = {c_text}, reference "
          f"{ref['exponent_c']}; {len(off)} of {len(errors)} targets more than 0.03 MW0 off"
          + (": " + ", ".join(off) if off else "")
          + f"; of the {len(pinned)} targets the corpus pins down (standard error <= 0.01 MW0), "
          f"{len(pinned_off)} off" + (": " + ", ".join(pinned_off) if pinned_off else ""))
PY
fi
