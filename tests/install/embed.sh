#!/usr/bin/env bash
# The library as another project gets it: install the build into a fresh prefix, build
# examples/embed against it with find_package(apathy) for plain x86-64, and run it on the
# built-in cohort (it checks every person's apathy face against the cohort's recorded truth). Then configure a
# core-only build of the source with CLI11 and every GL package made unfindable: it must not
# need them.
#   embed.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$1 source=$2 work=$3
rm -rf "$work" && mkdir -p "$work"

cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
for private in memory.hpp planted.hpp sources.hpp folds.hpp dataset_cache.hpp; do
  if [ -e "$work/prefix/include/apathy/$private" ]; then echo "installed a private header: $private"; exit 1; fi
done
test -f "$work/prefix/include/apathy/apathy.hpp"

# The exported targets carry no architecture flag: a consumer compiles for its own CPU choice, here
# plain x86-64 against a library built for this machine's (-march=native), and runs.
targets=$(find "$work/prefix" -name apathyTargets.cmake | head -1)
if grep -n -- "-march" "$(dirname "$targets")"/*.cmake; then echo "the installed targets carry an architecture flag"; exit 1; fi
grep -q "EIGEN_MAX_ALIGN_BYTES=64" "$targets" ||
  { echo "the installed targets do not carry Eigen's alignment"; exit 1; }
cmake -S "$source/examples/embed" -B "$work/embed" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS="-march=x86-64" >"$work/embed-configure.log"
cmake --build "$work/embed" >"$work/embed-build.log"
"$work/embed/embed" "$work/happiness.obj" "$work/happiness.png"
test -s "$work/happiness.obj" && test -s "$work/happiness.png"

cmake -S "$source" -B "$work/core-only" -DAPATHY_BUILD_CLI=OFF -DAPATHY_BUILD_VIEWER=OFF -DAPATHY_BUILD_PYTHON=OFF \
  -DAPATHY_BUILD_TESTS=OFF -DAPATHY_BUILD_BENCHMARKS=OFF -DCMAKE_DISABLE_FIND_PACKAGE_CLI11=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_OpenGL=ON -DCMAKE_DISABLE_FIND_PACKAGE_glfw3=ON -DCMAKE_DISABLE_FIND_PACKAGE_glm=ON \
  >"$work/core-only.log"
if grep -E "^(OSMESA|IMGUI|OPENGL|pybind11|CLI11|glfw3|glm|Python)[A-Za-z0-9_]*:" "$work/core-only/CMakeCache.txt"; then
  echo "the core-only build looked for a viewer or Python package"; exit 1
fi
echo "core-only configure: no CLI11, GL, OSMesa, ImGui or pybind11"
