#!/usr/bin/env bash
# Shared set-up for ./mixlab and ./run-tests: install the Debian packages the build needs,
# then configure and build with CMake. Sourced, not executed. Build logs go to stderr so that
# `./mixlab ... --json` keeps stdout for the JSON document alone.

MIXLAB_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

# One list, used by both commands. Runtime tools (gnuplot for figures) are here too; the Python
# module (apps/python) needs pybind11, the Python headers and numpy, its tests pytest.
MIXLAB_PACKAGES=(
  cmake g++ make pkg-config
  libboost-math-dev libgsl-dev libeigen3-dev libopencv-dev libpng-dev
  catch2 libcli11-dev nlohmann-json3-dev libtomlplusplus-dev libfmt-dev libfccp-dev
  libsqlite3-dev gnuplot-nox libopenmpi-dev openmpi-bin
  pybind11-dev python3-dev python3-numpy python3-pytest
)

mixlab_log() { echo "mixlab: $*" >&2; }

mixlab_ensure_packages() {
  local missing=()
  local p
  for p in "${MIXLAB_PACKAGES[@]}" "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null 2>&1 || { mixlab_log "need root or sudo to install: ${missing[*]}"; return 1; }
    sudo="sudo"
  fi
  mixlab_log "installing Debian packages: ${missing[*]}"
  $sudo apt-get update -qq >&2 || { mixlab_log "apt-get update failed"; return 1; }
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2 ||
    { mixlab_log "apt-get install failed for: ${missing[*]}"; return 1; }
}

# mixlab_build DIR BUILD_TYPE [extra cmake args...]
# Configures DIR when it has no cache yet, then builds incrementally (make decides what is stale).
mixlab_build() {
  local dir="$1" type="$2"
  shift 2
  if [ ! -f "$dir/CMakeCache.txt" ]; then
    mixlab_log "configuring $type build in $dir"
    cmake -S "$MIXLAB_ROOT" -B "$dir" -DCMAKE_BUILD_TYPE="$type" "$@" >"$dir.configure.log" 2>&1 ||
      { cat "$dir.configure.log" >&2; mixlab_log "CMake configure failed (log: $dir.configure.log)"; return 1; }
  fi
  local jobs
  jobs=$(nproc 2>/dev/null || echo 2)
  cmake --build "$dir" --parallel "$jobs" >"$dir.build.log" 2>&1 ||
    { tail -n 60 "$dir.build.log" >&2; mixlab_log "build failed (log: $dir.build.log)"; return 1; }
}

# The build's inputs as text, one line a file: path, modification time (ns) and size of every file
# CMake reads (CMakeLists.txt, *.cmake, sources, headers, the Python module's files) under stats/,
# prob/, dem/ and apps/, and of this file (so a changed package list counts); hidden files (editor
# swap files) and __pycache__ left out. A touched, added or removed file changes it. One `find`,
# no hashing: ./mixlab compares it with its stamp on every call.
mixlab_inputs_listing() {
  find "$MIXLAB_ROOT/CMakeLists.txt" "$MIXLAB_ROOT/scripts/setup.sh" "$MIXLAB_ROOT/stats" \
    "$MIXLAB_ROOT/prob" "$MIXLAB_ROOT/dem" "$MIXLAB_ROOT/apps" -type f -not -name '.*' \
    -not -path '*/__pycache__/*' -printf '%p %T@ %s\n'
}
