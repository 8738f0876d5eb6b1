#!/usr/bin/env bash
# Install what slidechain needs and is missing; idempotent (seconds when nothing is to do).
#   1. Debian packages (apt-get, only those not installed);
#   2. the Python environment .venv from requirements.txt (re-installed when that file changes);
#   3. the in-repo SPH solver (CMake, build/sph) when sph/ exists;
#   4. the FreeFEM plugins freefem/plugins/*.cpp (ff-c++, build/freefem; FF_LOADPATH in tools.env);
#   5. the OpenFOAM viscosity library (build/openfoam, tools/build_openfoam_lib.sh).
set -euo pipefail
cd "$(dirname "$0")/.."

APT_PACKAGES=(freefem++ libfreefem++ libfreefem++-dev libsuitesparse-dev openfoam libopenfoam g++ cmake ninja-build libgtest-dev
              nlohmann-json3-dev python3-venv)

missing=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

PY=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  echo "setup: creating .venv"
  "$PY" -m venv .venv
fi
stamp=.venv/.requirements.stamp
if [ ! -f "$stamp" ] || ! cmp -s requirements.txt "$stamp"; then
  echo "setup: installing Python requirements into .venv"
  .venv/bin/pip install -q --upgrade pip
  .venv/bin/pip install -q -r requirements.txt
  cp requirements.txt "$stamp"
fi

if [ -f sph/CMakeLists.txt ]; then
  if [ ! -f build/sph/build.ninja ]; then
    cmake -S sph -B build/sph -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
  fi
  cmake --build build/sph -j 2 > build/sph-build.log 2>&1 || { tail -40 build/sph-build.log; exit 1; }
fi
# FreeFEM plugins: rebuilt when the source is newer than the library. A plugin that calls UMFPACK
# (UMFPACKNR) is linked to the library FreeFEM itself uses, found through ldconfig.
# (awk reads to the end: an early exit would SIGPIPE ldconfig and fail the pipeline under pipefail)
umfpack_so=$(ldconfig -p | awk '/libumfpack\.so\.5 / && !f {f = $NF} END {print f}')
mkdir -p build/freefem
for src in freefem/plugins/*.cpp; do
  [ -e "$src" ] || continue
  so="build/freefem/$(basename "${src%.cpp}").so"
  if [ ! -f "$so" ] || [ "$src" -nt "$so" ]; then
    echo "setup: building FreeFEM plugin $so"
    libs=(); grep -q "umfpack_di_" "$src" && libs=("$umfpack_so")
    grep -q "cholmod_" "$src" && libs+=(-lcholmod)   # RichardsP1 (headers: libsuitesparse-dev)
    ( cd build/freefem && ff-c++ "../../$src" "${libs[@]}" > "$(basename "${src%.cpp}").log" 2>&1 ) \
      || { tail -40 "build/freefem/$(basename "${src%.cpp}").log"; exit 1; }
  fi
done
if [ -f openfoam_case/viscosity/slidechainRheology.C ]; then
  bash tools/build_openfoam_lib.sh
fi
echo "setup: ok"
