#!/usr/bin/env bash
# `make demo`: reads, checks, repairs and converts the Stanford bunny with the spheremorph tool.
# Usage: scripts/demo.sh BUILD_DIR
set -euo pipefail
build=${1:-build}
root=$(cd "$(dirname "$0")/.." && pwd)
tool="$build/spheremorph"
out="$root/out/demo"
mkdir -p "$out"

if [[ ! -d "$root/demo/node_modules/bunny" ]]; then
  echo "demo: installing the npm package 'bunny' (the Stanford bunny, public domain)"
  (cd "$root/demo" && npm install --no-audit --no-fund --silent)
fi

step() { printf '\n== %s\n$ %s\n' "$1" "${*:2}"; "${@:2}"; }

node "$root/demo/bunny-to-obj.mjs" "$out/bunny.obj"
node "$root/demo/bunny-to-obj.mjs" "$out/bunny_hole.obj" --drop-faces 3

step "Check the bunny" "$tool" check "$out/bunny.obj"
step "Convert it to every writable format" "$tool" convert "$out/bunny.obj" "$out/bunny.glb"
"$tool" -q convert "$out/bunny.obj" "$out/bunny.ply"
"$tool" -q convert "$out/bunny.obj" "$out/bunny.stl"
"$tool" -q convert "$out/bunny.obj" "$out/bunny.off"
step "Check the conversions" "$tool" -q check "$out/bunny.ply" "$out/bunny.stl" "$out/bunny.off" "$out/bunny.glb"
set +e
step "A bunny with three faces removed is not usable (exit 1)" "$tool" check "$out/bunny_hole.obj"
echo "exit code: $?"
set -e
step "Repair it by filling the hole" "$tool" repair "$out/bunny_hole.obj" --fill-holes -o "$out/bunny_repaired.obj"
step "The repaired bunny, as JSON" "$tool" check --json "$out/bunny_repaired.obj"

cat <<TXT

Demo done. Outputs are in $out:
  bunny.glb            open it in Blender (File > Import > glTF 2.0) or any glTF viewer
  bunny.{ply,stl,off}  the same mesh in the other formats
  bunny_repaired.obj   the holed bunny after 'repair --fill-holes'
TXT
