#!/usr/bin/env bash
# Build the slidechain viscosity library for Debian's OpenFOAM (ESI v1912), which ships no
# headers and no wmake (../shared/TOOLCHAIN.md):
#   1. the Debian source package of the same version (deb-src entry, apt-get source);
#   2. lnInclude folders of the few libraries the model needs (wmakeLnInclude);
#   3. one g++ call -> build/openfoam/libslidechainRheology.so (the laws themselves are the SPH
#      solver's plain C++14 header sph/include/slidechain_sph/rheology_laws.hpp: -Isph/include).
# Idempotent: each step is skipped when its result is there and newer than its inputs.
set -euo pipefail
cd "$(dirname "$0")/.."
SRC_PARENT=build/openfoam-src
OUT=build/openfoam/libslidechainRheology.so
VER=1912.200626
SRC="$SRC_PARENT/openfoam-OpenFOAM-v$VER"
LIBS=(OpenFOAM OSspecific/POSIX finiteVolume meshTools transportModels/incompressible
      transportModels/twoPhaseMixture)

if [ ! -f "$SRC/.lninclude.done" ]; then
  mkdir -p "$SRC_PARENT"
  if [ ! -f "$SRC_PARENT/openfoam_$VER.orig.tar.bz2" ]; then
    if ! grep -rqs "deb-src" /etc/apt/sources.list.d/ /etc/apt/sources.list 2>/dev/null; then
      SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
      sed 's/^Types: deb$/Types: deb-src/' /etc/apt/sources.list.d/debian.sources \
        | $SUDO tee /etc/apt/sources.list.d/slidechain-src.sources > /dev/null
      $SUDO apt-get update -qq
    fi
    (cd "$SRC_PARENT" && apt-get source --download-only "openfoam=${VER}-1" > /dev/null 2>&1 \
      || apt-get source --download-only openfoam > /dev/null)
  fi
  echo "openfoam-lib: unpacking headers of OpenFOAM v$VER"
  patterns=("*/wmake/*")
  for l in "${LIBS[@]}"; do patterns+=("*/src/$l/*"); done
  tar -C "$SRC_PARENT" -xjf "$SRC_PARENT/openfoam_$VER.orig.tar.bz2" --wildcards "${patterns[@]}"
  for l in "${LIBS[@]}"; do
    WM_PROJECT_DIR="$PWD/$SRC" "$SRC/wmake/wmakeLnInclude" -u "$SRC/src/$l" > /dev/null 2>&1
  done
  touch "$SRC/.lninclude.done"
fi

MODEL=openfoam_case/viscosity/slidechainRheology
LAWS=sph/include/slidechain_sph/rheology_laws.hpp
if [ ! -f "$OUT" ] || [ "$MODEL.C" -nt "$OUT" ] || [ "$MODEL.H" -nt "$OUT" ] || [ "$LAWS" -nt "$OUT" ]; then
  echo "openfoam-lib: compiling $OUT"
  mkdir -p "$(dirname "$OUT")"
  INC=()
  for l in "${LIBS[@]}"; do INC+=("-I$SRC/src/$l/lnInclude"); done
  g++ -std=c++14 -m64 -DWM_ARCH_OPTION=64 -DWM_DP -DWM_LABEL_SIZE=32 -O2 -DNoRepository \
      -ftemplate-depth-100 -fPIC -shared -Wno-old-style-cast -Wno-attributes \
      "${INC[@]}" -Iopenfoam_case/viscosity -Isph/include "$MODEL.C" -o "$OUT.tmp" \
      -L/usr/lib \
      -lincompressibleTransportModels -lfiniteVolume -lOpenFOAM
  mv "$OUT.tmp" "$OUT"
fi
