#!/bin/bash
# ctest Headless.GPUBundle: the GPU bundle staged (unpacked, not compressed) from this build,
#  1. every library tetra-bench-egl loads resolves into the bundle's lib/, except glibc, the
#     loader and GLVND, which the target provides (make-gpu-bundle.sh);
#  2. the bundle's data folder holds every file the scenes of the quick run read (it runs with
#     TETRAVOLUME_DATA_DIR set to it);
#  3. gpu-check.sh stops on llvmpipe (exit 4) unless TETRAVOLUME_ALLOW_SOFTWARE_GL=1;
#  4. with it, a reduced quick run (bluntfin, whose data the bundle carries; rc-exact and
#     cp-exact, 64x64, 1 frame) writes a JSON of 2 runs, both ok, on the egl backend.
#   usage: check-bundle-stage.sh BUILD_DIR WORK_DIR
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build=${1:?usage: check-bundle-stage.sh BUILD_DIR WORK_DIR}
work=${2:?usage: check-bundle-stage.sh BUILD_DIR WORK_DIR}
fail() { echo "check-bundle-stage: FAILED: $*"; exit 1; }
rm -rf "$work"; mkdir -p "$work"
stage="$work/bundle"
BUNDLE_STRIP=0 "$here/make-gpu-bundle.sh" --stage "$build" "$stage" || fail "staging"

excluded='^(libc|libm|libmvec|libpthread|libdl|librt|libresolv|libutil|libanl|ld-linux[-a-z0-9_]*|linux-vdso|libEGL|libOpenGL|libGLX|libGLdispatch|libGL)\.so'
outside=$(LD_LIBRARY_PATH="$stage/lib" ldd "$stage/bin/tetra-bench-egl" |
  awk '$2 == "=>" {print $1, $3}' | while read -r soname path; do
    [[ "$soname" =~ $excluded ]] || [[ "$path" == "$stage/lib/"* ]] || echo "$soname=$path"
  done)
[ -z "$outside" ] || fail "libraries loaded from outside the bundle: $outside"
echo "check-bundle-stage: $(ls "$stage/lib" | wc -l) libraries, all of the closure but glibc and GLVND"

GPU_CHECK_OUT="$work/refused" "$stage/gpu-check.sh" > "$work/refused.log" 2>&1
rc=$?
renderer=$(sed -n 's/.*"gl_renderer":"\([^"]*\)".*/\1/p' "$work/refused/gl-info.json" 2>/dev/null)
case "$renderer" in
  *llvmpipe*) [ $rc = 4 ] || fail "gpu-check.sh on '$renderer' exited $rc, not 4 (stop on software GL)";;
  *) echo "check-bundle-stage: GL is '$renderer' (rc $rc): the software-GL stop is not exercised";;
esac

TETRAVOLUME_ALLOW_SOFTWARE_GL=1 GPU_CHECK_QUICK=1 GPU_CHECK_SIZE=64 GPU_CHECK_FRAMES=1 \
  GPU_CHECK_SCENES=bluntfin GPU_CHECK_METHODS=rc-exact,cp-exact \
  GPU_CHECK_OUT="$work/quick" TETRAVOLUME_CACHE_DIR="$work/cache" "$stage/gpu-check.sh" ||
  fail "gpu-check.sh quick run exited $?"
json="$work/quick/bench.json"
[ -s "$json" ] || fail "no $json"
grep -q '"backend": "egl"' "$json" || fail "$json does not name the egl backend"
ok=$(grep -c '"status": "ok"' "$json")
[ "$ok" = 2 ] || fail "$ok of 2 runs ok in $json"
rm -rf "$stage" # 130 MB of libraries; the logs and JSON stay
echo "check-bundle-stage: passed ($ok runs ok from the staged bundle)"
