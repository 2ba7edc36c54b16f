#!/bin/bash
# TetraVolume's GPU check: tetra-bench through EGL (no X server) on this machine's GPU.
#   usage: ./gpu-check.sh            in the unpacked bundle (tar xJf gpu-bundle.tar.xz), or
#          ./gpu-check.sh            beside gpu-bundle.tar.xz: it unpacks it there first
#
# 1. Prints the GL that EGL gives (tetra-bench-egl --gl-info) and stops if it is a software
#    rasterizer (llvmpipe, softpipe, SWR), unless TETRAVOLUME_ALLOW_SOFTWARE_GL=1.
# 2. Runs tetra-bench --backend egl, methods rc-exact, rc-partial, cp-exact, cp-partial, auto and
#    vtk-projected-tetra at 1024x1024, 32 timed frames, on the six standard scenes (bench.json,
#    bench.md, speed-accuracy.png), then on the generated 10M-tet scene big10m
#    (bench-big10m.json, bench-big10m.md, speed-accuracy-big10m.png).
# 3. Saves nvidia-smi's report (when nvidia-smi exists) before and after, gl-info.json and the
#    logs, all in one folder: GPU_CHECK_OUT, default ./gpu-check-<date>.
#
# Environment:
#   TETRAVOLUME_ALLOW_SOFTWARE_GL=1  run on a software rasterizer too (e.g. Mesa's llvmpipe)
#   GPU_CHECK_QUICK=1       the short version: grid16 and bluntfin, 256x256, 2 frames, no big10m
#   GPU_CHECK_OUT=DIR       the output folder
#   GPU_CHECK_TIMEOUT=S     bound per scene and method, standard scenes (default 120 s; quick 600)
#   GPU_CHECK_BIG_TIMEOUT=S bound per method on big10m (default 60 s)
#   GPU_CHECK_SIZE=N, GPU_CHECK_FRAMES=N, GPU_CHECK_SCENES=a,b, GPU_CHECK_METHODS=a,b
#                           another size, frame count, standard scene list or method list
#   __EGL_VENDOR_LIBRARY_FILENAMES=/usr/share/glvnd/egl_vendor.d/10_nvidia.json  where GLVND
#                           does not find the NVIDIA driver's EGL by itself (a container)
#   EGL_PLATFORM, TV_EGL_DEVICE: see the EGL window (Testing/Headless/tvEGLWindow.h)
#
# Time on a 16-core machine with one GPU (an estimate, not measured: no GPU machine was at hand
# when this was written): 42 (scene, method) runs, each its own process. A standard scene builds
# in under 2 s; its exact CPU reference (2 views at 1024x1024, made once per scene, then cached)
# takes about 3 s on 2 cores at 512x512 (docs/results.md), so about 2 s at 1024x1024 on 16;
# 34 GPU frames take under 3 s even at 10 fps. So about 5 s per run, 3 min for the 36 runs.
# big10m: generation and mesh build about 10-20 s per run (it is built in each process), its
# reference once (a minute or less on 16 cores), frames at a few fps for the GPU methods;
# vtk-projected-tetra sorts 10M tets on the CPU each frame and may reach the 60 s bound.
# So about 3-5 min for big10m, 6-8 min in all; the bounds cap it at 36x120 + 6x60 s in the
# worst case (every run hanging).
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
say() { echo "gpu-check: $*"; }
die() { echo "gpu-check: $1" >&2; exit "${2:-1}"; }

# Beside the archive: unpack it here, then run the unpacked copy.
if [ ! -x "$here/bin/tetra-bench-egl" ]; then
  archive="$here/gpu-bundle.tar.xz"
  [ -f "$archive" ] || die "no bin/tetra-bench-egl here and no $archive to unpack" 2
  say "unpacking $archive"
  tar -xJf "$archive" -C "$here" || die "cannot unpack $archive (tar with xz needed)" 2
  exec "$here/tetravolume-gpu-bundle/gpu-check.sh" "$@"
fi

export LD_LIBRARY_PATH="$here/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export TETRAVOLUME_DATA_DIR="$here/data"
export TETRAVOLUME_CACHE_DIR="${TETRAVOLUME_CACHE_DIR:-$here/cache}"
unset DISPLAY
bench="$here/bin/tetra-bench-egl"
out="${GPU_CHECK_OUT:-$PWD/gpu-check-$(date +%Y%m%d-%H%M%S)}"
mkdir -p "$out" "$TETRAVOLUME_CACHE_DIR" || die "cannot make $out" 2
out="$(cd "$out" && pwd)"
t0=$SECONDS

# The libraries the target provides (glibc, GLVND): name what is missing, not a loader error.
missing=$(ldd "$bench" 2>&1 | awk '/not found/ {print $1}' | tr '\n' ' ')
if [ -n "$missing" ]; then
  die "missing system libraries: $missing
  (GLVND: on Debian/Ubuntu apt-get install libegl1 libopengl0 libgl1; plus the GPU driver's EGL)" 3
fi

# 1. The GL EGL gives us.
if ! "$bench" --backend egl --gl-info > "$out/gl-info.json" 2> "$out/gl-info.log"; then
  cat "$out/gl-info.log" >&2
  die "no EGL context (see above and $out/gl-info.log). Is the GPU driver's EGL installed? With
  GLVND, __EGL_VENDOR_LIBRARY_FILENAMES names its vendor file (NVIDIA: 10_nvidia.json)" 3
fi
field() { sed -n "s/.*\"$1\":\"\\([^\"]*\\)\".*/\\1/p" "$out/gl-info.json"; }
renderer="$(field gl_renderer)"
say "GL renderer: $renderer"
say "GL version:  $(field gl_version); vendor: $(field gl_vendor)"
say "EGL context: $(field context)"
case "$renderer" in
  *llvmpipe*|*softpipe*|*SWR*|*"Software Rasterizer"*|"")
    if [ "${TETRAVOLUME_ALLOW_SOFTWARE_GL:-0}" != 1 ]; then
      die "STOP: EGL gave a software rasterizer ('$renderer'), not a GPU; no GPU figures would
  come of this run. Check the GPU driver's EGL (__EGL_VENDOR_LIBRARY_FILENAMES, /dev/nvidia*,
  /dev/dri), or set TETRAVOLUME_ALLOW_SOFTWARE_GL=1 to run on it anyway" 4
    fi
    say "software rasterizer allowed (TETRAVOLUME_ALLOW_SOFTWARE_GL=1): these are NOT GPU figures";;
esac

smi() {
  command -v nvidia-smi > /dev/null || return 0
  { nvidia-smi; nvidia-smi --query-gpu=name,driver_version,memory.total,memory.used,clocks.sm,clocks.max.sm,power.draw --format=csv; } > "$out/nvidia-smi-$1.txt" 2>&1
}
smi before

# 2. The runs.
methods=rc-exact,rc-partial,cp-exact,cp-partial,auto,vtk-projected-tetra
if [ "${GPU_CHECK_QUICK:-0}" = 1 ]; then
  scenes=grid16,bluntfin size=256 frames=2 big="" timeout=${GPU_CHECK_TIMEOUT:-600}
else
  scenes=grid16,grid32,bluntfin,loxpost,combustion,torus size=1024 frames=32 big=big10m
  timeout=${GPU_CHECK_TIMEOUT:-120}
fi
size=${GPU_CHECK_SIZE:-$size} frames=${GPU_CHECK_FRAMES:-$frames}
scenes=${GPU_CHECK_SCENES:-$scenes} methods=${GPU_CHECK_METHODS:-$methods}
run() { # NAME SCENES TIMEOUT
  say "tetra-bench --backend egl --scene $2 --method $methods --size $size --frames $frames"
  "$bench" --backend egl --scene "$2" --method "$methods" --size "$size" --frames "$frames" \
    --timeout-s "$3" --json "$out/$1.json" --chart "$out/speed-accuracy${1#bench}.png" \
    --markdown "$out/$1.md" 2>&1 | tee "$out/$1.log" |
    grep --line-buffered -E "^tetra-bench: [^ ]+ [^ ]+: (ok|unsupported|error|timeout|crashed)"
  local rc=${PIPESTATUS[0]}
  [ $rc = 0 ] && [ -s "$out/$1.json" ] || die "tetra-bench exited $rc; see $out/$1.log" 5
}
run bench "$scenes" "$timeout"
[ -z "$big" ] || run bench-big10m "$big" "${GPU_CHECK_BIG_TIMEOUT:-60}"
smi after

ok=$(cat "$out"/bench*.json | grep -c '"status": "ok"')
bad=$(cat "$out"/bench*.json | grep -cE '"status": "(error|timeout|crashed)"')
say "done in $((SECONDS - t0)) s: $ok runs ok, $bad failed (error, timeout or crashed); results in $out"
ls "$out" | sed 's/^/  /'
