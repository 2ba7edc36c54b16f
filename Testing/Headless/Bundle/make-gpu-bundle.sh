#!/bin/bash
# Writes the self-contained GPU bundle: tetra-bench-egl (tetra-bench's EGL backend: a GPU with
# no X server), the shared libraries it loads, the data of the standard scenes and gpu-check.sh,
# as one tar.xz of at most BUNDLE_MAX_MIB (56) MiB.
#   usage: make-gpu-bundle.sh BUILD_DIR ARCHIVE        (./run gpu-bundle calls it)
#          make-gpu-bundle.sh --stage BUILD_DIR DIR    the unpacked bundle in DIR, no archive
#   env:   BUNDLE_MAX_MIB (56), BUNDLE_STRIP (1: strip the copies), BUNDLE_XZ ("-T2 -9")
#
# The libraries are tetra-bench-egl's ldd closure, less what the target machine must provide
# itself because those libraries belong to its own system or its GPU driver:
#   - glibc (libc, libm, libpthread, libdl, librt, ...) and the dynamic loader: they must match
#     each other and the kernel's;
#   - GLVND's vendor-neutral GL libraries (libEGL, libOpenGL, libGLX, libGLdispatch and
#     libGL): they dispatch to the GPU driver's own libraries (libEGL_nvidia, libEGL_mesa) and
#     must come with them.
# Nothing else is loaded at run time: VTK's object factories are initialised at link time
# (vtk_module_autoinit), the text of the chart uses VTK's embedded fonts, and MPI is linked
# (through VTK's parallel modules) but never initialised, so none of its plugins is opened.
set -euo pipefail
stage_only=0
[ "${1:-}" != --stage ] || { stage_only=1; shift; }
build=${1:?usage: make-gpu-bundle.sh [--stage] BUILD_DIR ARCHIVE|DIR}
archive=${2:?usage: make-gpu-bundle.sh [--stage] BUILD_DIR ARCHIVE|DIR}
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
data="$(cd "$here/../../Data" && pwd)"
max_mib=${BUNDLE_MAX_MIB:-56}
bench="$build/bin/tetra-bench-egl"
die() { echo "gpu-bundle: $*" >&2; exit 1; }
[ -x "$bench" ] || die "no $bench (configure found no EGL: install libegl-dev, then ./run build)"

# Libraries the target provides (see above), by soname prefix.
excluded='^(libc|libm|libmvec|libpthread|libdl|librt|libresolv|libutil|libanl|ld-linux[-a-z0-9_]*|linux-vdso|libEGL|libOpenGL|libGLX|libGLdispatch|libGL)\.so'

stage="$(mktemp -d)"
trap 'rm -rf "$stage"' EXIT
top="$stage/tetravolume-gpu-bundle"
[ $stage_only = 0 ] || { rm -rf "$archive"; mkdir -p "$archive"; top="$(cd "$archive" && pwd)"; }
mkdir -p "$top/bin" "$top/lib" "$top/data" "$top/cache"

cp "$bench" "$top/bin/"
# The ldd closure (ldd lists every library loaded, transitively), less the excluded ones.
missing=$(ldd "$bench" | awk '/not found/ {print $1}')
[ -z "$missing" ] || die "tetra-bench-egl needs libraries this machine lacks: $missing"
ldd "$bench" | awk '$2 == "=>" && $3 ~ /^\// {print $1, $3}' | while read -r soname path; do
  if [[ "$soname" =~ $excluded ]]; then
    echo "$soname" >> "$stage/excluded.txt"
  else
    cp -L "$path" "$top/lib/$soname"
  fi
done
if [ "${BUNDLE_STRIP:-1}" = 1 ]; then
  strip --strip-unneeded "$top/bin/"* "$top/lib/"*
fi

# The data of the standard scenes (tvScenes.cxx reads them under $TETRAVOLUME_DATA_DIR): the
# three NASA PLOT3D data sets and their notices. grid16/grid32, torus and big10m are generated;
# torus's TetGen mesh is seeded from the build's cache when it is there (else made on first use).
for d in bluntfin lox_post combustion; do cp -r "$data/$d" "$top/data/"; done
cp "$data/Copyright-VTKData.txt" "$data/PROVENANCE.md" "$top/data/"
cp "$build"/cache/torus_*.vtu "$top/cache/" 2>/dev/null || true

cp "$here/gpu-check.sh" "$top/"
chmod +x "$top/gpu-check.sh"
{
  echo "TetraVolume GPU bundle"
  echo "made: $(date -u +%Y-%m-%dT%H:%MZ) from $(git -C "$here" describe --always --dirty 2>/dev/null || echo unknown)"
  echo "on:   $(. /etc/os-release && echo "$PRETTY_NAME"), $(uname -m)"
  echo "run:  ./gpu-check.sh (see its header)"
  echo "the target provides: glibc, the dynamic loader, GLVND (libEGL, libOpenGL, libGLX, libGLdispatch, libGL) and its GL driver"
  echo "not shipped (the target's): $(sort -u "$stage/excluded.txt" | tr '\n' ' ')"
} > "$top/MANIFEST.txt"
(cd "$top" && find . -type f | sort | xargs du -b | awk '{printf "%10d %s\n", $1, $2}') >> "$top/MANIFEST.txt"

if [ $stage_only = 1 ]; then
  echo "gpu-bundle: staged in $top ($(du -sb "$top" | cut -f1) bytes)"
  exit 0
fi
mkdir -p "$(dirname "$archive")"
rm -f "$archive"
# shellcheck disable=SC2086
tar -C "$stage" -cf - tetravolume-gpu-bundle | xz ${BUNDLE_XZ:--T2 -9} > "$archive.tmp"
mv "$archive.tmp" "$archive"
cp "$here/gpu-check.sh" "$(dirname "$archive")/gpu-check.sh"
bytes=$(stat -c %s "$archive")
echo "gpu-bundle: wrote $archive: $((bytes / 1048576)).$(( (bytes % 1048576) * 10 / 1048576 )) MiB" \
  "($(du -sb "$top/lib" | cut -f1) bytes of $(ls "$top/lib" | wc -l) libraries," \
  "$(du -sb "$top/bin" | cut -f1) of binaries, $(du -sb "$top/data" "$top/cache" | awk '{s+=$1} END {print s}') of data, unpacked)"
if [ "$bytes" -gt $((max_mib * 1048576)) ]; then
  echo "gpu-bundle: ERROR: $archive is $bytes bytes, over the limit of $max_mib MiB" >&2
  exit 1
fi
