#!/usr/bin/python3
"""montage.py end to end: a small tetra-bench run with --images, then its montage checked
pixel for pixel: the tiles' layout, the reference tile's image equal to the reference PNG,
and a method's error tile equal to gain * |method - reference| (clamped).

usage: test_montage.py TETRA_BENCH MONTAGE_PY WORKDIR
"""
import json
import os
import shutil
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[2])))
import montage  # noqa: E402

bench, script, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
size = 48
methods = ["reference", "cp-constant", "cp-exact"]
out_json = os.path.join(work, "bench.json")
subprocess.run([bench, "--scene", "grid16", "--method", ",".join(methods), "--size", str(size),
                "--frames", "1", "--images", work, "--json", out_json], check=True)
subprocess.run([sys.executable, script, out_json, work], check=True)

ok = True


def check(cond, msg):
    global ok
    print(("ok:   " if cond else "FAIL: ") + msg)
    ok = ok and cond


m = montage.read_png(os.path.join(work, "grid16-montage.png"))
ref = montage.read_png(os.path.join(work, "grid16-reference.png"))
cpc = montage.read_png(os.path.join(work, "grid16-cp-constant.png"))
tile_h = montage.LABEL_H + 2 * size
check(m.shape[:2] == (tile_h, 3 * size + 2 * montage.GAP),
      "montage is 3 tiles wide and one row high: %s" % (m.shape[:2],))
with open(out_json) as f:
    order = [r["method"] for r in json.load(f)["scenes"][0]["results"]]
check(order[0] == "reference", "the reference comes first in the run: %s" % order)
y0 = montage.LABEL_H
check(np.array_equal(m[y0:y0 + size, 0:size], ref), "tile 1 holds the reference's image")
x1 = order.index("cp-constant") * (size + montage.GAP)
check(np.array_equal(m[y0:y0 + size, x1:x1 + size], cpc), "the cp-constant tile holds its image")
err = np.clip(np.abs(cpc - ref) * 10.0, 0, 255).astype(np.uint8).astype(np.float64)
got = m[y0 + size:y0 + 2 * size, x1:x1 + size]
check(np.array_equal(got, err), "its error tile is 10 |cp-constant - reference|")
check(err.max() > 0, "cp-constant differs from the reference somewhere (the error tile shows "
      "something: max %g)" % err.max())
check(m[0:montage.LABEL_H, 0:size].max() > 0, "the reference tile has a label")

# --strip: one tile per scene (one here), the method's image under its label.
strip_png = os.path.join(work, "strip.png")
subprocess.run([sys.executable, script, out_json, work, "--strip", "cp-constant", "--out",
                strip_png], check=True)
s = montage.read_png(strip_png)
check(s.shape[:2] == (montage.LABEL_H + size, size), "the strip is one tile: %s" % (s.shape[:2],))
check(np.array_equal(s[montage.LABEL_H:, :], cpc), "the strip's tile holds cp-constant's image")
check(s[0:montage.LABEL_H].max() > 0, "the strip's tile has a label")
check(montage.feature_of("bluntfin-mip") == "maximum intensity" and
      montage.feature_of("torus-shade") == "shading" and montage.feature_of("grid16") == "grid16",
      "a scene's feature comes from its name's suffix")
sys.exit(0 if ok else 1)
