#!/usr/bin/python3
"""Side-by-side panels of two tetra-bench images (--images DIR) and their difference.

usage: compose_difference.py A.png B.png OUT.png [--gain 10]
Writes A | B | gain * |A - B| (8-bit RGB, clamped) as one PNG, and prints the largest
channel difference and the fraction of pixels differing by more than 1/255. The PNG reading
and writing are montage.py's (every method of a run side by side).
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from montage import read_png, write_png  # noqa: E402


def main():
    p = argparse.ArgumentParser()
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("out")
    p.add_argument("--gain", type=float, default=10.0)
    args = p.parse_args()
    a, b = read_png(args.a), read_png(args.b)
    if a.shape != b.shape:
        raise SystemExit("images differ in size")
    d = np.abs(a - b)
    print("max channel difference %.4f, pixels off by > 1/255: %.4f"
          % (d.max() / 255.0, (d.max(axis=2) > 1.0).mean()))
    gap = np.full((a.shape[0], 4, 3), 255.0)
    write_png(args.out, np.concatenate([a, gap, b, gap, np.clip(d * args.gain, 0, 255)], axis=1))


if __name__ == "__main__":
    main()
