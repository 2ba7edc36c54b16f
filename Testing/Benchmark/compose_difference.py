#!/usr/bin/python3
"""Side-by-side panels of two tetra-bench images (--images DIR) and their difference.

usage: compose_difference.py A.png B.png OUT.png [--gain 10]
Writes A | B | gain * |A - B| (8-bit RGB, clamped) as one PNG, and prints the largest
channel difference and the fraction of pixels differing by more than 1/255.
"""
import argparse

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkIOImage import vtkPNGReader, vtkPNGWriter


def read(path):
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    w, h, _ = img.GetDimensions()
    a = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(h, w, -1)
    return a[:, :, :3].astype(np.float64)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("out")
    p.add_argument("--gain", type=float, default=10.0)
    args = p.parse_args()
    a, b = read(args.a), read(args.b)
    if a.shape != b.shape:
        raise SystemExit("images differ in size")
    d = np.abs(a - b)
    print("max channel difference %.4f, pixels off by > 1/255: %.4f"
          % (d.max() / 255.0, (d.max(axis=2) > 1.0).mean()))
    gap = np.full((a.shape[0], 4, 3), 255.0)
    panel = np.concatenate([a, gap, b, gap, np.clip(d * args.gain, 0, 255)], axis=1)
    h, w, _ = panel.shape
    img = vtkImageData()
    img.SetDimensions(w, h, 1)
    arr = numpy_to_vtk(panel.reshape(-1, 3).astype(np.uint8), deep=True)
    img.GetPointData().SetScalars(arr)
    wr = vtkPNGWriter()
    wr.SetFileName(args.out)
    wr.SetInputData(img)
    wr.Write()


if __name__ == "__main__":
    main()
