#!/usr/bin/env bash
# Issue 6 figures on rendered corpora whose reference model is known: trains on the sample
# corpus (videos: tracked and segmented; and the truth tracks and labels given directly)
# and prints the held-out curve RMSE (MW0) of each model against the truth curves of a
# second corpus with other syllables and another seed. Usage:
#   DVM=build/release/bin/dvm scripts/measure-training.sh [OUT_DIR] [SEED]
set -euo pipefail
cd "$(dirname "$0")/.."
dvm=${DVM:-build/release/bin/dvm}
out=${1:-out/measure-training}
seed=${2:-99}
face=/usr/share/doc/facedetect/examples/grace_hopper_512x512.jpg
render=(--model samples/corpus/reference_model.json --face "$face" --size 320x240
        --mouth-width-px 60 --noise 2)
mkdir -p "$out"
held_list="$out/held_out.txt"
printf '%s\n' a2 o4 e2 yi3 wu2 yu1 er3 bo1 pu1 mi2 fo2 de2 tu1 ni3 lu4 ge1 ke4 he1 \
  ji4 qu1 xi2 zhu1 chi2 shu1 re4 zu3 ce4 sa1 > "$held_list"
rm -rf "$out/train" "$out/held"
$dvm render-corpus --syllables samples/corpus/syllables.txt -o "$out/train" "${render[@]}" >/dev/null
$dvm render-corpus --syllables "$held_list" -o "$out/held" --seed "$seed" "${render[@]}" >/dev/null
for d in train held; do
  sed -E 's/^([^#\t]+)\.mp4\t/\1.truth.csv|\1.TextGrid\t/' "$out/$d/manifest.tsv" > "$out/$d/truth.tsv"
done
$dvm batch "$out/train/manifest.tsv" -o "$out/video_model.json" --cache "$out/cache" --jobs 2 >/dev/null
$dvm train "$out/train/truth.tsv" -o "$out/truth_model.json" >/dev/null
video=$($dvm eval --model "$out/video_model.json" "$out/held/truth.tsv" | awk '$1=="all"{print $NF}')
truth=$($dvm eval --model "$out/truth_model.json" "$out/held/truth.tsv" | awk '$1=="all"{print $NF}')
echo "held-out curve RMSE vs truth, model trained from the videos:        $video MW0 (target <= 0.02)"
echo "held-out curve RMSE vs truth, model trained from truth tracks+labels: $truth MW0 (target <= 0.005)"
if command -v python3 >/dev/null; then
  python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
ref = json.load(open("samples/corpus/reference_model.json"))
finals = "a o e i u v er ii".split()
for name in ("video_model", "truth_model"):
    m = json.load(open(f"{out}/{name}.json"))
    def worst(names):
        return max((abs(m["visemes"][v][p]["target"] - ref["visemes"][v][p]["target"]), v, p)
                   for v in names for p in m["parameters"])
    initials = [v for v in m["visemes"] if v not in finals]
    f, i = worst(finals), worst(initials)
    print(f"{name}: largest target error, finals {f[0]:.4f} MW0 ({f[1]} {f[2]}), "
          f"initials {i[0]:.4f} MW0 ({i[1]} {i[2]}); c = {m['exponent_c']:.3f} (reference "
          f"{ref['exponent_c']})")
PY
fi
