#!/usr/bin/env python3
"""Compares two keyfit.keys files: channels, key frames, and the largest relative difference of
values and tangents. Used by compare_results.sh when two key files are not byte-identical.
    compare_keys.py A.json B.json"""
import json
import sys


def relative(x, y):
    return 0.0 if x == y else abs(x - y) / max(abs(x), abs(y))


def main(a_path, b_path):
    a, b = json.load(open(a_path)), json.load(open(b_path))
    channels, frames, worst, where = 0, 0, 0.0, ""
    for ca, cb in zip(a["channels"], b["channels"]):
        label = f"{ca['joint']}.{ca['channel']}"
        if [k["frame"] for k in ca["keys"]] != [k["frame"] for k in cb["keys"]]:
            frames += 1
            channels += 1
            continue
        numbers = lambda keys: [x for k in keys for x in [k["value"], *k["in"], *k["out"]]]
        differences = [relative(x, y) for x, y in zip(numbers(ca["keys"]), numbers(cb["keys"]))]
        if any(differences):
            channels += 1
            if max(differences) > worst:
                worst, where = max(differences), label
    print(f"{channels} channels differ, {frames} of them in key frames; "
          f"largest relative difference elsewhere {worst:.3g} {where}")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
