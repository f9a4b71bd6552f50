#!/usr/bin/env python3
"""Draws what the reference alignments in this folder were read from (issue 3).

Not run by the tests. Needs python3-numpy and python3-matplotlib (Debian packages).

  draw_reference.py ../shared/media/mandarin/paddlespeech_zh.wav out.png 1300 2100 \
      [paddlespeech_zh.tsv]

Three panels over [t0_ms, t1_ms]: a spectrogram (25 ms Hann windows every 2 ms, 80 dB
range); the short-time energy with the 80-1000 Hz and >3 kHz band energies (voicing and
frication); the zero-crossing rate. With a .tsv, its syllable starts are drawn as
vertical lines and the nuclei as dotted ones. Praat's pitch and formant tracks, the other
half of the evidence, came from `To Pitch: 0.005, 75, 500` and `To Formant (burg): 0.005,
5, 5500, 0.025, 50` listed every 10 ms.
"""
import sys
import wave

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def read_wav(path):
    with wave.open(path) as w:
        rate = w.getframerate()
        x = np.frombuffer(w.readframes(w.getnframes()), dtype=np.int16).astype(float) / 32768
    return rate, x - x.mean()


def read_reference(path):
    rows = [line.split("\t") for line in open(path) if line.strip() and not line.startswith("#")]
    return [float(r[1]) for r in rows], [float(r[3]) for r in rows]


def main(argv):
    wav, out, t0, t1 = argv[1], argv[2], float(argv[3]), float(argv[4])
    starts, nuclei = read_reference(argv[5]) if len(argv) > 5 else ([], [])
    rate, x = read_wav(wav)
    hop, win = int(rate * 0.002), int(rate * 0.025)
    frames = np.stack([x[i * hop:i * hop + win] for i in range((len(x) - win) // hop)])
    t = (np.arange(len(frames)) * hop + win / 2) / rate * 1000
    energy = 10 * np.log10(np.mean(frames ** 2, axis=1) + 1e-12)
    zcr = np.sum(np.abs(np.diff(np.sign(frames), axis=1)) > 0, axis=1) / (win / rate)
    spec = np.abs(np.fft.rfft(frames * np.hanning(win), n=1024, axis=1)) ** 2
    f = np.fft.rfftfreq(1024, 1 / rate)
    db = 10 * np.log10(spec + 1e-12)
    m = (t >= t0) & (t <= t1)
    fig, ax = plt.subplots(3, 1, figsize=(22, 11), sharex=True,
                           gridspec_kw={"height_ratios": [3, 1.3, 1]})
    ax[0].imshow(db[m].T, origin="lower", aspect="auto", extent=[t[m][0], t[m][-1], 0, f[-1]],
                 vmin=db.max() - 80, vmax=db.max(), cmap="gray_r")
    ax[0].set_ylim(0, min(8000, f[-1]))
    low, high = (f >= 80) & (f < 1000), f >= 3000
    ax[1].plot(t[m], energy[m], "k", label="energy (25 ms)")
    ax[1].plot(t[m], 10 * np.log10(spec[m][:, low].sum(1) + 1e-12) - 30, "b", lw=0.8, label="80-1000 Hz - 30")
    ax[1].plot(t[m], 10 * np.log10(spec[m][:, high].sum(1) + 1e-12) - 30, "r", lw=0.8, label="> 3 kHz - 30")
    ax[1].legend(loc="lower right")
    ax[2].plot(t[m], zcr[m], "g")
    for a in ax:
        a.grid(True)
        a.tick_params(labelbottom=True)
        for s in (s for s in starts if t0 <= s <= t1):
            a.axvline(s, color="m", lw=0.8)
        for n in (n for n in nuclei if t0 <= n <= t1):
            a.axvline(n, color="m", lw=0.8, ls=":")
    ax[2].set_xticks(np.arange(np.ceil(t0 / 50) * 50, t1, 50))
    plt.tight_layout()
    plt.savefig(out, dpi=60)


if __name__ == "__main__":
    main(sys.argv)
