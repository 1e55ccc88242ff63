#!/usr/bin/env bash
# Installs the Debian packages apathy needs, only those missing (sudo when not root), then the
# Khronos glTF validator for the export tests (npm, into tools/gltf-validator, from its lock file).
#   install-deps.sh              everything the whole build needs (CLI, viewer, Python, tests, benchmarks)
#   install-deps.sh --viewer     only what the viewer needs (scripts/demo.sh): no test tools, no npm
#   install-deps.sh --tests      everything, and the style checks' tools (clang-format, clang-tidy)
#   install-deps.sh --sanitizers everything, and what the clang sanitizer and fuzzing build needs
set -euo pipefail
mode=${1:-}

# The library and the viewer (a window under Xvfb when there is no display).
packages=(
  cmake ninja-build g++ pkg-config
  libeigen3-dev libtinyobjloader-dev nlohmann-json3-dev libcli11-dev zlib1g-dev
  libglfw3-dev libimgui-dev libglm-dev libosmesa6-dev libgl-dev libopengl-dev libegl-dev libstb-dev
  libdlib-dev libdlib-data
  # dlib's CMake config links these by their .so names, which libdlib-dev does not pull in
  # (a fresh Debian 12 failed the viewer's link on libjpeg.so without them).
  libjpeg-dev libblas-dev liblapack-dev
  xvfb xauth
)
if [ "$mode" != "--viewer" ]; then
  # The tests, the benchmarks, the Python module, and the glTF validator (on Node.js: Debian's,
  # unless a node and npm are already installed).
  packages+=(doctest-dev libbenchmark-dev python3-numpy xdotool libtinygltf-dev pybind11-dev python3-dev time)
  if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
    packages+=(nodejs npm)
  fi
fi
# The test suite checks the layout (.clang-format) and the library's lint (.clang-tidy).
if [ "$mode" = "--tests" ]; then
  packages+=(clang-format clang-tidy)
fi
# scripts/test-sanitizers.sh builds with clang: its sanitizer and libFuzzer runtimes, and OpenMP.
if [ "$mode" = "--sanitizers" ]; then
  packages+=(clang libclang-rt-14-dev libomp-14-dev)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  run_as_root=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "apathy: need root or sudo to install ${missing[*]}" >&2; exit 1; }
    run_as_root=(sudo)
  fi
  "${run_as_root[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${run_as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

[ "$mode" = "--viewer" ] && exit 0
validator="$(cd "$(dirname "$0")/../tools/gltf-validator" && pwd)"
if [ ! -f "$validator/node_modules/gltf-validator/package.json" ]; then
  echo "installing the glTF validator (npm ci in tools/gltf-validator)"
  npm ci --prefix "$validator" --no-audit --no-fund --loglevel=error
fi
