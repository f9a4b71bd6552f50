#!/usr/bin/env bash
# Installs every Debian 12 package dvm needs to build, test and run its benchmarks.
# Idempotent: when everything is present it only asks dpkg and returns in well under a second.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libopencv-dev opencv-data           # tracking, rendering, plots; face cascade
  libceres-dev libeigen3-dev          # fitting
  libsndfile1-dev                     # audio files (WAV, FLAC, Ogg Vorbis)
  libavformat-dev libavcodec-dev libavfilter-dev libavutil-dev libswscale-dev libswresample-dev
  libgtest-dev                        # tests
  libcli11-dev                        # command-line parsing (header-only, Debian-kept)
  nlohmann-json3-dev                  # model JSON (header-only, Debian-kept)
  libespeak-ng-dev espeak-ng-data     # synthetic Mandarin speech with true phone times
  gcin-voice                          # real isolated Mandarin syllables (benchmarks, tests)
  praat                               # the peer the segmenter is compared against
  facedetect                          # ships a face photograph for composited renders
  ffmpeg                              # reference decoder timings, test streams
  fonts-dejavu-core
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
