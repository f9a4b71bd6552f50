#!/usr/bin/env bash
# The main job on the bundled sample, end to end: installs and builds dvm, renders the
# sample corpus (56 recordings of espeak-ng speech with a talking mouth drawn from a known
# reference model), trains a model from the videos (tracking the lips, segmenting the
# audio with the transcripts), evaluates it against the tracked curves and against the
# renderer's truth, and plots a recording's tracked curve against the trained model's
# (the paper's figure 4). Outputs go to out/demo/. Set DVM=path/to/dvm to skip the
# install and build steps and use that binary.
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ -z "${DVM:-}" ]]; then
  bash scripts/install-deps.sh
  bash scripts/build.sh release
  DVM=build/release/bin/dvm
fi
dvm=$DVM
out=out/demo
face=/usr/share/doc/facedetect/examples/grace_hopper_512x512.jpg  # package facedetect
jobs=$(nproc)
rm -rf "$out/corpus"
mkdir -p "$out"

echo "== rendering the sample corpus into $out/corpus" >&2
$dvm render-corpus --syllables samples/corpus/syllables.txt \
  --model samples/corpus/reference_model.json -o "$out/corpus" \
  --face "$face" --size 320x240 --mouth-width-px 60 --noise 2

echo "== training from the videos" >&2
$dvm train "$out/corpus/manifest.tsv" -o "$out/model.json" --jobs "$jobs"
$dvm model --check "$out/model.json"

echo "== evaluating: the model against the tracked curves" >&2
$dvm eval --model "$out/model.json" "$out/corpus/manifest.tsv" --report "$out/eval.json" \
  --jobs "$jobs" | sed -n '1p;$p'
# The renderer's truth as ready TRACK.csv|LABELS pairs: the model against the true curves.
sed -E 's/^([^#\t]+)\.mp4\t/\1.truth.csv|\1.TextGrid\t/' "$out/corpus/manifest.tsv" \
  > "$out/corpus/truth.tsv"
echo "== evaluating: the model against the true curves" >&2
$dvm eval --model "$out/model.json" "$out/corpus/truth.tsv" --report "$out/eval_truth.json" \
  | sed -n '1p;$p'

echo "== plotting cv_ba1: tracked curve against the model's" >&2
$dvm track "$out/corpus/cv_ba1.mp4" -o "$out/cv_ba1.track.csv"
$dvm plot --model "$out/model.json" --labels "$out/corpus/cv_ba1.TextGrid" \
  --track "$out/cv_ba1.track.csv" -p all -o "$out/cv_ba1.png"

# The trained model speaks a new utterance: 一安培 (yi1 an1 pei2, the paper's figure 4b).
$dvm synth --model "$out/model.json" --labels samples/yi1_an1_pei2.TextGrid \
  --fps 100 -o "$out/yi1_an1_pei2.curves.csv"
$dvm plot --model "$out/model.json" --labels samples/yi1_an1_pei2.TextGrid \
  -p all -o "$out/yi1_an1_pei2.png"
echo "wrote $out/model.json, $out/eval.json, $out/eval_truth.json, $out/cv_ba1.png," \
  "$out/yi1_an1_pei2.curves.csv and $out/yi1_an1_pei2.png" >&2
