#!/usr/bin/env bash
# `make demo`: reads, checks, repairs and converts the Stanford bunny with the spheremorph tool,
# then morphs it into a generated blob (and, when ../shared/meshes is beside the checkout, Spot the
# cow into the bunny there, with features, read in place), draws the last morph as a sheet and a
# GIF, and says how to look at it in the web viewer.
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
node "$root/demo/blob-obj.mjs" "$out/blob.obj"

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

step "Morph the bunny into a blob (a closed genus-0 shape made by demo/blob-obj.mjs)" \
  "$tool" morph "$out/bunny.obj" "$out/blob.obj" -o "$out/bunny_blob.glb" \
  --frames 5 --frames-dir "$out/bunny_blob_frames" --report "$out/bunny_blob.json"

morphs="  bunny_blob.glb       the bunny (t = 0) into the blob (t = 1)"
view="$out/bunny_blob.glb"
shared=$(cd "$root/../shared/meshes" 2>/dev/null && pwd || true)
if [[ -n $shared && -f "$shared/spot.obj" && -f "$shared/bunny.obj" ]]; then
  step "Morph two meshes of ../shared/meshes, read in place: Spot the cow into the bunny, with the feature stage (paper section 5) and the bunny moved onto the cow" \
    "$tool" morph "$shared/spot.obj" "$shared/bunny.obj" -o "$out/spot_bunny.glb" \
    --features auto --aligned --report "$out/spot_bunny.json"
  morphs+=$'\n'"  spot_bunny.glb       Spot the cow into the Stanford bunny (../shared/meshes), with features"
  view="$out/spot_bunny.glb"
fi

stem=$(basename "$view" .glb)
step "Draw the morph off-screen: five pictures at t = 0 ... 1 side by side" \
  "$tool" render "$view" -o "$out/${stem}_sheet.png" --sheet 5 --size 240x240
step "... and as an animated GIF" \
  "$tool" render "$view" -o "$out/$stem.gif" --frames 36 --fps 18 --size 320x320

cat <<TXT

Demo done. Outputs are in $out:
$morphs
$(printf '  %-20s %s' "${stem}_sheet.png" "the morph at t = 0, 0.25, 0.5, 0.75, 1 ('spheremorph render --sheet 5')")
$(printf '  %-20s %s' "$stem.gif" "the morph playing, t = 0 -> 1 -> 0 ('spheremorph render OUT.gif')")
                       each .glb is one mesh whose morph targets are B and 7 in-between
                       shapes (arap), and an animation that plays t = 0 -> 1 -> 0 over 4 s;
                       to look at it:
                         in a browser: $tool view $view
                           (then open the URL it prints; Ctrl-C stops it)
                         Blender: File > Import > glTF 2.0, then play the timeline (Space)
                         three.js editor: https://threejs.org/editor/, drag the file in
                         Khronos glTF sample viewer: https://github.khronos.org/glTF-Sample-Viewer-Release/
  bunny_blob_frames/   the same morph as 5 OBJ files at t = 0, 0.25, 0.5, 0.75, 1
  bunny_blob.json      the morph's report: seconds per stage, both certificates, merged size, invariants
  bunny.glb            the bunny alone (Blender: File > Import > glTF 2.0, or any glTF viewer)
  bunny.{ply,stl,off}  the same mesh in the other formats
  bunny_repaired.obj   the holed bunny after 'repair --fill-holes'
TXT
