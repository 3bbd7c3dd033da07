#!/usr/bin/env bash
# IceT for data-parallel rendering (issue 15). Debian ships IceT only inside ParaView: installing
# `paraview` would pull in Qt, GDAL, VTK and more (hundreds of MB, minutes of CI). Instead the two
# .deb files are downloaded (apt-get download: no install, no root) and only IceT is extracted:
# libvtkIceTCore (needs libc, libm) and libvtkIceTMPI (+ libmpi), and the headers, into
# VOLCAST_ICET_ROOT (default ~/.cache/volcast/icet, shared by checkouts). Idempotent; quiet when
# IceT is already there; skipped (CMake then builds without MPI rendering) when MPI is missing.
set -euo pipefail
root="${VOLCAST_ICET_ROOT:-$HOME/.cache/volcast/icet}"
[ -f "$root/lib/libvtkIceTMPI-pv5.11.so" ] && [ -f "$root/include/IceTMPI.h" ] && exit 0
if ! dpkg-query -W -f='${Status}' libopenmpi-dev 2>/dev/null | grep -q "install ok installed"; then
  echo "setup: IceT skipped (libopenmpi-dev is not installed)"
  exit 0
fi
echo "setup: unpacking IceT from paraview's .deb files into $root"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
download() {
  (cd "$work" && apt-get download paraview paraview-dev >"$work/log" 2>&1)
}
if ! download; then
  # A fresh machine may have no package lists yet.
  sudo=()
  [ "$(id -u)" -ne 0 ] && command -v sudo >/dev/null && sudo=(sudo)
  "${sudo[@]}" apt-get update -qq >>"$work/log" 2>&1 || true
  if ! download; then
    cat "$work/log" >&2
    echo "setup: apt-get download paraview paraview-dev failed (log above)" >&2
    exit 1
  fi
fi
mkdir -p "$work/x"
for deb in "$work"/paraview_*.deb "$work"/paraview-dev_*.deb; do
  dpkg-deb --fsys-tarfile "$deb" |
    tar -x -C "$work/x" --wildcards '*libvtkIceTCore-pv*.so.*' '*libvtkIceTMPI-pv*.so.*' \
      '*vtkicet/src/include/IceT.h' '*vtkicet/src/include/IceTConfig.h' \
      '*vtkicet/src/include/IceTMPI.h' 2>/dev/null || true
done
mkdir -p "$root/lib" "$root/include"
cp "$work"/x/usr/include/paraview-*/vtkicet/src/include/IceT{,Config,MPI}.h "$root/include/"
for lib in Core MPI; do
  real="$(cd "$work/x/usr/lib" && ls */libvtkIceT$lib-pv5.11.so.* | grep -v '\.so\.1$' | head -1)"
  cp "$work/x/usr/lib/$real" "$root/lib/"
  name="$(basename "$real")"
  ln -sf "$name" "$root/lib/libvtkIceT$lib-pv5.11.so.1"  # the SONAME
  ln -sf "$name" "$root/lib/libvtkIceT$lib-pv5.11.so"    # the linker's name
done
version="$(dpkg-deb -f "$work"/paraview_*.deb Version)"
echo "IceT from Debian paraview $version (libvtkIceTCore, libvtkIceTMPI, headers)" >"$root/SOURCE"
echo "setup: IceT ready ($(du -sh "$root" | cut -f1))"
