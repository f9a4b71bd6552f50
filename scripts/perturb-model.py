#!/usr/bin/env python3
"""Writes another plausible reference model: a dvm model JSON moved by seeded amounts.

For measuring training on rendered corpora whose reference is not the sample corpus' own
(issue 6: "others with other seeds and reference models"). The moves follow the fit
tests' synthetic references (tests/fit/synthetic_corpus.cpp, ReferenceModel): c moved by
up to ±0.1 with every θ rescaled so that the decay over 100 ms stays put, targets ±0.04
MW0 (openings never below 0, the bilabials' opening kept closed), θ ×0.75–1.35, peak
offsets ±15 ms, each initial's α ×0.7–1.4, the silence's rates and offsets, and the
closure rules' C in [20, 40] and window in [30, 55] ms. Standard library only.

    python3 scripts/perturb-model.py samples/corpus/reference_model.json 5 -o ref5.json
"""

import argparse
import json
import os
import random
import sys

FINALS = {"a", "o", "e", "i", "u", "v", "er", "ii"}
CLOSED = {"b", "p", "m"}


def perturb(model, seed):
    rng = random.Random(seed)
    c_from = model["exponent_c"]
    c_to = min(1.3, max(1.0, c_from + rng.uniform(-0.1, 0.1)))
    model["exponent_c"] = round(c_to, 4)
    rescale = 100.0 ** (c_from - c_to)  # θ·100^c unchanged
    for name in sorted(model["visemes"]):
        entry = model["visemes"][name]
        alpha = 1.0 if name in FINALS else rng.uniform(0.7, 1.4)
        offset = rng.uniform(-15.0, 15.0)
        for parameter in model["parameters"]:
            d = entry[parameter]
            d["alpha"] = round(d["alpha"] * alpha, 4)
            d["theta_before"] = round(d["theta_before"] * rescale * rng.uniform(0.75, 1.35), 6)
            d["theta_after"] = round(d["theta_after"] * rescale * rng.uniform(0.75, 1.35), 6)
            d["offset_ms"] = round(d["offset_ms"] + offset + rng.uniform(-5.0, 5.0), 2)
            move = rng.uniform(-0.04, 0.04)
            if not (parameter == "opening" and name in CLOSED):
                d["target"] = round(max(0.0, d["target"] + move), 4)
    for parameter in model["parameters"]:
        s = model["silence"][parameter]
        for side in ("left", "right"):
            s[side]["theta"] = round(s[side]["theta"] * rescale * rng.uniform(0.75, 1.3), 6)
            s[side]["offset_ms"] = round(s[side]["offset_ms"] + rng.uniform(-25.0, 25.0), 2)
        s["right"]["alpha"] = round(s["right"]["alpha"] * rng.uniform(0.8, 1.25), 4)
    for rule in model["closure"]:
        rule["C"] = round(rng.uniform(20.0, 40.0), 3)
        rule["window_ms"] = round(rng.uniform(30.0, 55.0), 2)
    model.pop("training", None)
    return model


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("model", help="the model JSON to start from")
    parser.add_argument("seed", type=int)
    parser.add_argument("-o", "--output", required=True, help="where to write (- for stdout)")
    args = parser.parse_args()
    try:
        with open(args.model, encoding="utf-8") as f:
            model = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"perturb-model: {args.model}: {e}")
    try:
        text = json.dumps(perturb(model, args.seed), indent=2) + "\n"
    except (KeyError, TypeError, AttributeError) as e:
        sys.exit(f"perturb-model: {args.model}: not a dvm model (missing or malformed {e})")
    if args.output == "-":
        sys.stdout.write(text)
        return
    tmp = args.output + ".tmp"
    try:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, args.output)
    except OSError as e:
        try:
            os.remove(tmp)
        except OSError:
            pass
        sys.exit(f"perturb-model: cannot write {args.output}: {e.strerror or e}")


if __name__ == "__main__":
    main()
