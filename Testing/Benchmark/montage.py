#!/usr/bin/python3
"""Every method of a tetra-bench run side by side, each over its error image.

usage: montage.py BENCH.json IMAGES_DIR [--gain 10] [--columns 6]
       montage.py BENCH.json IMAGES_DIR --strip METHOD --out STRIP.png

For each scene of BENCH.json whose view 0 images are in IMAGES_DIR (tetra-bench --images),
writes IMAGES_DIR/<scene>-montage.png: one tile per method that ran (status ok), in the run's
order, the reference first. A tile is the method's image, its label (method, ms per frame,
rmse against the reference) and below it gain * |image - reference| (8-bit RGB, clamped), so
that what each method does and where it is wrong read at a glance. A method that did not run
gets a tile with its status and reason instead of images. Prints one line per montage.

With --strip METHOD: one row, one tile per scene (in the run's order) of METHOD's image under
a label naming the feature the scene shows (its name's -mip, -clip, -iso or -shade), the
scene and METHOD's rmse: the README's image per feature from a `tetra-bench --suite
features --images DIR` run. A scene where METHOD did not run is left out and said.
"""
import argparse
import json
import os
import textwrap

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkIOImage import vtkPNGReader, vtkPNGWriter
from vtkmodules.vtkRenderingCore import vtkTextProperty, vtkTextRenderer
import vtkmodules.vtkRenderingFreeType  # noqa: F401 (registers the text renderer)

LABEL_H = 34
GAP = 4


def read_png(path):
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    w, h, _ = img.GetDimensions()
    a = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(h, w, -1)
    return a[::-1, :, :3].astype(np.float64)  # top row first


def write_png(path, rgb):
    h, w, _ = rgb.shape
    img = vtkImageData()
    img.SetDimensions(w, h, 1)
    flat = np.ascontiguousarray(rgb[::-1]).reshape(-1, 3).astype(np.uint8)
    img.GetPointData().SetScalars(numpy_to_vtk(flat, deep=True))
    wr = vtkPNGWriter()
    wr.SetFileName(path)
    wr.SetInputData(img)
    wr.Write()


def text_block(lines, width, height, size=12):
    """White text on black, `lines` from the top-left, as an RGB array of width x height."""
    out = np.zeros((height, width, 3))
    prop = vtkTextProperty()
    prop.SetFontSize(size)
    prop.SetColor(1.0, 1.0, 1.0)
    prop.SetFontFamilyToCourier()
    renderer = vtkTextRenderer.GetInstance()
    y = 2
    for line in lines:
        img = vtkImageData()
        dims = [0, 0]
        if not renderer.RenderString(prop, line, img, dims, 72):
            continue
        w, h, _ = img.GetDimensions()
        a = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(h, w, -1)[::-1]
        tw, th = min(dims[0], width - 4, w), min(dims[1], height - y, h)
        if tw <= 0 or th <= 0:
            break
        alpha = a[:th, :tw, 3:4] / 255.0
        out[y:y + th, 2:2 + tw] = np.maximum(out[y:y + th, 2:2 + tw], 255.0 * alpha)
        y += th + 2
    return out


def label_of(res):
    name = res.get("method", "?")
    if res.get("status") != "ok":
        return [name, str(res.get("status"))]
    ms = res.get("ms_per_frame")
    rmse = res.get("rmse")
    second = "%.0f ms" % ms if isinstance(ms, (int, float)) else ""
    if isinstance(rmse, (int, float)) and name != "reference":
        second += "  rmse %.1e" % rmse
    return [name, second]


def image_path(images, scene, method):
    return os.path.join(images, "%s-%s.png" % (scene, method))


def tile(res, img, ref, gain, w, h):
    """The label over the image over the error image (or the reason, for a method that did
    not run); `img` is the method's image, None where it has none."""
    col = [text_block(label_of(res), w, LABEL_H)]
    if img is not None:
        if img.shape[:2] != (h, w):
            raise SystemExit("%s is %dx%d, not %dx%d" % (
                image_path("", res["scene"], res["method"]), img.shape[1], img.shape[0], w, h))
        col.append(img)
        if ref is not None and res["method"] != "reference":
            col.append(np.clip(np.abs(img - ref) * gain, 0, 255))
        else:
            col.append(text_block(["(the reference:", " errors are", " against it)"], w, h))
    else:
        why = str(res.get("reason") or res.get("error") or "no image")
        col.append(text_block(textwrap.wrap(why, max(8, w // 8))[:12], w, 2 * h))
    return np.concatenate(col, axis=0)


def montage(scene, images, gain, columns):
    name = scene["name"]
    results = [dict(r, scene=name) for r in scene.get("results", [])]
    results.sort(key=lambda r: r.get("method") != "reference")
    # Each image read once: the methods that ran and wrote one, and the reference.
    imgs = {}
    for r in results:
        path = image_path(images, name, r["method"])
        if r.get("status") == "ok" and os.path.exists(path):
            imgs[r["method"]] = read_png(path)
    if not imgs:
        return None
    ref_path = image_path(images, name, "reference")
    ref = imgs.get("reference")
    if ref is None and os.path.exists(ref_path):
        ref = read_png(ref_path)
    h, w, _ = next(iter(imgs.values())).shape
    tiles = [tile(r, imgs.get(r["method"]), ref, gain, w, h) for r in results]
    columns = min(columns, len(tiles))
    th = LABEL_H + 2 * h
    rows = []
    for i in range(0, len(tiles), columns):
        row = tiles[i:i + columns]
        row += [np.zeros((th, w, 3))] * (columns - len(row))
        gap = np.full((th, GAP, 3), 96.0)
        parts = []
        for t in row:
            parts += [t, gap]
        rows.append(np.concatenate(parts[:-1], axis=1))
        rows.append(np.full((GAP, rows[-1].shape[1], 3), 96.0))
    out = image_path(images, name, "montage")
    write_png(out, np.concatenate(rows[:-1], axis=0))
    return out


FEATURES = {"mip": "maximum intensity", "clip": "clipping planes", "iso": "isosurfaces",
            "shade": "shading"}


def feature_of(scene):
    suffix = scene.rsplit("-", 1)[-1] if "-" in scene else ""
    return FEATURES.get(suffix, scene)


def strip(bench, images, method, out):
    """One row of METHOD's image per scene, each under its feature's label."""
    tiles = []
    for scene in bench.get("scenes", []):
        name = scene["name"]
        res = next((r for r in scene.get("results", []) if r.get("method") == method), None)
        path = image_path(images, name, method)
        if res is None or res.get("status") != "ok" or not os.path.exists(path):
            print("montage: strip: %s left out (%s %s)" % (
                name, method, res.get("status") if res else "did not run"))
            continue
        img = read_png(path)
        h, w, _ = img.shape
        rmse = res.get("rmse")
        second = "%s, %s" % (name, method)
        if isinstance(rmse, (int, float)) and method != "reference":
            second += " %.0e" % rmse
        tiles.append(np.concatenate([text_block([feature_of(name), second], w, LABEL_H), img]))
    if not tiles:
        raise SystemExit("montage.py: no scene of the run has a %s image" % method)
    if len({t.shape for t in tiles}) != 1:
        raise SystemExit("montage.py: the strip's images differ in size")
    gap = np.full((tiles[0].shape[0], GAP, 3), 96.0)
    parts = []
    for t in tiles:
        parts += [t, gap]
    write_png(out, np.concatenate(parts[:-1], axis=1))
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("json")
    p.add_argument("images")
    p.add_argument("--gain", type=float, default=10.0)
    p.add_argument("--columns", type=int, default=6)
    p.add_argument("--strip", metavar="METHOD", help="one row: METHOD's image per scene")
    p.add_argument("--out", help="the strip's PNG (with --strip)")
    args = p.parse_args()
    with open(args.json) as f:
        bench = json.load(f)
    if args.strip:
        if not args.out:
            raise SystemExit("montage.py: --strip needs --out STRIP.png")
        print("montage: strip %s" % strip(bench, args.images, args.strip, args.out))
        return
    made = 0
    for scene in bench.get("scenes", []):
        out = montage(scene, args.images, args.gain, max(1, args.columns))
        if out:
            print("montage: %s (errors x%g against the reference)" % (out, args.gain))
            made += 1
    if made == 0:
        raise SystemExit("montage.py: no scene of %s has images in %s" % (args.json, args.images))


if __name__ == "__main__":
    main()
