#!/usr/bin/env bash
# Builds bench/quasi-static/quasi_static_idt.cpp (the event-driven quasi-static IDT without inertia,
# a reference check, not part of mixlab) against the Release library that ./mixlab builds, and runs
# the three cases of docs/lab.md "Nor dropping the dynamics" on one thread:
#
#   bench/quasi-static/run.sh [OUT_DIR]       (default out/quasi-static; about 70 s)
#
# Installs libsuitesparse-dev (CHOLMOD) besides mixlab's packages. Each case prints one summary line
# (stiffness, first break, peak, breaks, events, solves, times) and writes its curve to OUT_DIR.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/../../scripts/setup.sh"
out=${1:-$MIXLAB_ROOT/out/quasi-static}
mkdir -p "$MIXLAB_ROOT/build" "$out"
mixlab_ensure_packages libsuitesparse-dev
mixlab_build "$MIXLAB_ROOT/build/release" Release -DMIXLAB_BUILD_TESTS=OFF
exe="$MIXLAB_ROOT/build/release/quasi_static_idt"
g++ -std=c++20 -O2 -DNDEBUG -I"$MIXLAB_ROOT/dem/include" -I/usr/include/suitesparse \
  "$here/quasi_static_idt.cpp" -o "$exe.tmp" "$MIXLAB_ROOT/build/release/dem/libmixlab_dem.a" \
  -lcholmod -ltomlplusplus -lopencv_core -lopencv_imgproc -fopenmp -ldl
mv "$exe.tmp" "$exe"
presets="$MIXLAB_ROOT/data/materials/presets"
cd "$MIXLAB_ROOT"
echo "homogeneous 2 mm:";  "$exe" homogeneous 2 "$out/homogeneous-2mm.csv" "$MIXLAB_ROOT/data"
echo "Superpave-C 1 mm:";  "$exe" "$presets/mixture-hard_limestone-Superpave-C-1mm.toml" 1 "$out/superpave-c-1mm.csv" "$MIXLAB_ROOT/data"
echo "Superpave-C 0.5 mm (the bench's case):"
"$exe" "$presets/mixture-hard_limestone-Superpave-C-0.5mm.toml" 0.5 "$out/superpave-c-0.5mm.csv" "$MIXLAB_ROOT/data"
