#!/usr/bin/env bash
# Rebuilds assets/ict/face.npz, the built-in face, from an ICT-FaceKit checkout (byte for byte:
# the same kit gives the same file). Usage: scripts/make-face-asset.sh [FACEKIT_DIR]
# (default: $ICT_FACEKIT_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
kit="${1:-${ICT_FACEKIT_DIR:-}}"
[ -n "$kit" ] || { echo "usage: scripts/make-face-asset.sh FACEKIT_DIR (the folder holding FaceXModel/)" >&2; exit 2; }
scripts/build.sh
build/cli/apathy import face-asset --facekit "$kit" --out assets/ict/face.npz --force
echo "rebuild apathy (scripts/build.sh) to embed the new asset"
