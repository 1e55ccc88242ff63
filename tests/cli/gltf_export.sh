#!/usr/bin/env bash
# apathy export-gltf end to end: the built-in face's .glb (emotions and pursuit axes) passes the
# Khronos glTF validator with zero errors; an existing file is refused and left as it was.
# usage: gltf_export.sh APATHY_CLI WORK_DIR VALIDATOR_DIR
set -euo pipefail
cli="$1" work="$2" validator="$3"
command -v node >/dev/null || { echo "node is not installed (scripts/install-deps.sh installs it)"; exit 1; }
[ -f "$validator/node_modules/gltf-validator/package.json" ] ||
  { echo "the glTF validator is not installed in $validator (scripts/install-deps.sh installs it)"; exit 1; }
rm -rf "$work" && mkdir -p "$work"

"$cli" export-gltf --data builtin --person p007 --axes --out "$work/p007.glb"
"$cli" export-gltf --data procedural --person-weights p000=0.5,p001=0.5 --out "$work/mix.glb"
node "$validator/validate.js" "$work/p007.glb" "$work/mix.glb" | tee "$work/report.txt"
grep -q "p007.glb: 0 errors" "$work/report.txt"
grep -q "mix.glb: 0 errors" "$work/report.txt"

# Without --force an existing file is an error (exit 2, one line naming it) and is not touched.
before="$(sha256sum "$work/p007.glb")"
set +e
"$cli" export-gltf --data procedural --person p001 --out "$work/p007.glb" 2>"$work/stderr.txt"
code=$?
set -e
[ "$code" -eq 2 ] || { echo "expected exit code 2, got $code"; exit 1; }
[ "$(wc -l <"$work/stderr.txt")" -eq 1 ] && grep -q "p007.glb" "$work/stderr.txt"
[ "$(sha256sum "$work/p007.glb")" = "$before" ]
echo "ok"
