#!/bin/bash
# Proof that the GPU bundle is self-contained: a bare Debian 12 (debootstrap minbase) with only
# GLVND and Mesa's EGL/GL driver packages (no VTK, no ParaView, no compiler) gets the archive,
# unpacks it and runs TETRAVOLUME_ALLOW_SOFTWARE_GL=1 GPU_CHECK_QUICK=1 ./gpu-check.sh, which must
# render on llvmpipe through EGL and write the JSON. Run by hand (root, a Debian mirror, minutes):
#   usage: Testing/Headless/Bundle/bundle-chroot-check.sh [ARCHIVE]   (default out/gpu-bundle.tar.xz)
#   env:   BUNDLE_CHROOT (default /tmp/bundle-chroot; an existing finished one is reused unless
#          FRESH=1), KEEP=0 removes the chroot afterwards, CHECK_OUT (default out/bundle-chroot-check)
set -u
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
archive="$(realpath "${1:-$top/out/gpu-bundle.tar.xz}")"
root=${BUNDLE_CHROOT:-/tmp/bundle-chroot}
result=${CHECK_OUT:-$top/out/bundle-chroot-check}
# GLVND (libegl1, libopengl0, libgl1 with libglx0) and Mesa's EGL vendor and DRI drivers
# (llvmpipe); xz-utils for tar -J.
packages="libegl1 libegl-mesa0 libgl1-mesa-dri libopengl0 libgl1 xz-utils"
say() { echo "bundle-chroot-check: $*"; }
[ "$(id -u)" = 0 ] || { say "needs root (debootstrap, chroot, mounts)"; exit 2; }
[ -f "$archive" ] || { say "no $archive (./run gpu-bundle makes it)"; exit 2; }
mirror=$(sed -n 's/^URIs: *//p' /etc/apt/sources.list.d/*.sources 2>/dev/null | head -1)
[ -n "$mirror" ] || mirror=$(awk '/^deb /{print $2; exit}' /etc/apt/sources.list 2>/dev/null)
[ -n "$mirror" ] || { say "no Debian mirror in apt's sources"; exit 2; }

mounts="dev/pts dev proc sys"
unmount() { for m in $mounts; do mountpoint -q "$root/$m" && umount -l "$root/$m"; done; }
cleanup() { unmount; [ "${KEEP:-1}" = 1 ] || rm -rf "$root"; }
trap cleanup EXIT
unmount
if [ "${FRESH:-0}" = 1 ] || [ ! -f "$root/.debootstrap-done" ]; then
  rm -rf "$root"
  say "debootstrap --variant=minbase bookworm $root $mirror"
  debootstrap --variant=minbase bookworm "$root" "$mirror" > "$root.log" 2>&1 ||
    { say "debootstrap failed: see $root.log"; exit 1; }
  touch "$root/.debootstrap-done"
fi
mount --bind /dev "$root/dev"; mount --bind /dev/pts "$root/dev/pts"
mount -t proc proc "$root/proc"; mount -t sysfs sys "$root/sys"
cp /etc/resolv.conf "$root/etc/resolv.conf" 2>/dev/null
in_root() { chroot "$root" /usr/bin/env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME=/root "$@"; }
if [ ! -f "$root/.bundle-chroot-ready" ]; then
  say "installing $packages"
  in_root /bin/bash -c "apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q \
    --no-install-recommends $packages" >> "$root.log" 2>&1 || { say "apt-get failed: see $root.log"; exit 1; }
  touch "$root/.bundle-chroot-ready"
fi
vtk=$(in_root dpkg-query -W -f='${Package}\n' | grep -iE 'vtk|paraview' | tr '\n' ' ')
[ -z "$vtk" ] || { say "the chroot has VTK or ParaView packages ($vtk): not a proof"; exit 1; }
say "chroot: $(in_root dpkg-query -W -f='${Package}\n' | wc -l) packages, none of VTK or ParaView;" \
  "GL: $(in_root dpkg-query -W -f='${Package} ' libegl1 libegl-mesa0 libgl1-mesa-dri libopengl0 libgl1)"

rm -rf "$root/opt/gpu-check"; mkdir -p "$root/opt/gpu-check"
cp "$archive" "$root/opt/gpu-check/gpu-bundle.tar.xz"
cp "$top/Testing/Headless/Bundle/gpu-check.sh" "$root/opt/gpu-check/"
say "running TETRAVOLUME_ALLOW_SOFTWARE_GL=1 GPU_CHECK_QUICK=1 ./gpu-check.sh in the chroot"
t0=$SECONDS
in_root /bin/bash -c "cd /opt/gpu-check && TETRAVOLUME_ALLOW_SOFTWARE_GL=1 GPU_CHECK_QUICK=1 \
  GPU_CHECK_OUT=/opt/gpu-check/out ./gpu-check.sh" 2>&1 | tee "$root.run.log"
rc=${PIPESTATUS[0]}
took=$((SECONDS - t0))
rm -rf "$result"; mkdir -p "$result"
cp -r "$root/opt/gpu-check/out/." "$result/" 2>/dev/null
cp "$root.run.log" "$result/chroot-run.log"
json="$result/bench.json"
fail() { say "FAILED: $*"; exit 1; }
[ "$rc" = 0 ] || fail "gpu-check.sh exited $rc (log: $result/chroot-run.log)"
[ -s "$json" ] || fail "no bench.json"
grep -q '"backend": "egl"' "$json" || fail "bench.json does not name the egl backend"
grep -q '"gl_renderer": "llvmpipe' "$json" || fail "bench.json does not name llvmpipe"
ok=$(grep -c '"status": "ok"' "$json")
[ "$ok" -ge 12 ] || fail "$ok of the 12 runs ok"
say "passed in $took s: the bundle rendered on llvmpipe through EGL in a bare Debian 12 ($ok runs ok);" \
  "results in $result"
