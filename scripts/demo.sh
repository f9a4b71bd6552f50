#!/usr/bin/env bash
# The main job on the bundled sample: installs, builds, then synthesises the curves of the
# sample utterance 一安培 (yi1 an1 pei2, the paper's figure 4b) from the sample model and
# plots them in the manner of the paper's figures. Outputs go to out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh release
dvm=build/release/bin/dvm
mkdir -p out/demo
$dvm model --check samples/sample_model.json
$dvm synth --model samples/sample_model.json --labels samples/yi1_an1_pei2.TextGrid \
  --fps 100 -o out/demo/yi1_an1_pei2.curves.csv
$dvm plot --model samples/sample_model.json --labels samples/yi1_an1_pei2.TextGrid \
  -p all -o out/demo/yi1_an1_pei2.png
echo "wrote out/demo/yi1_an1_pei2.curves.csv and out/demo/yi1_an1_pei2.png" >&2
