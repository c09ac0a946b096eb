#!/usr/bin/env bash
# Makes the pictures of README.md and docs/how-it-works.md (docs/images/) with the tool itself,
# from the meshes of ../shared/meshes read in place. Run after a build:
#   bash scripts/make-images.sh [BUILD_DIR]
# A minute or two on 2 cores (the morphs with features dominate).
set -euo pipefail
build=${1:-build}
root=$(cd "$(dirname "$0")/.." && pwd)
tool="$build/spheremorph"
meshes="$root/../shared/meshes"
out="$root/docs/images"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
run() { echo "+ ${*#$tool }" >&2; "$@" >/dev/null; }

# A mesh, its initial sphere map and its optimised (equiareal) map, in the mesh's colours
# (the paper's Figures 1 and 2).
run "$tool" -q map "$meshes/spot.obj" -o "$work/spot_init.ply" --max-iterations 0
run "$tool" -q map "$meshes/spot.obj" -o "$work/spot_sphere.ply" --objective equiareal
run "$tool" render "$meshes/spot.obj" -o "$out/spot_mesh.png" --size 320x320 --view side --wire
run "$tool" render "$work/spot_init.ply" -o "$out/spot_init_map.png" --size 320x320 --view side \
  --wire --colours-from "$meshes/spot.obj"
run "$tool" render "$work/spot_sphere.ply" -o "$out/spot_sphere_map.png" --size 320x320 \
  --view side --wire --colours-from "$meshes/spot.obj"

# Feature regions (Figure 4).
run "$tool" render "$meshes/human_man.obj" -o "$out/human_regions.png" --regions --view front \
  --size 320x320
run "$tool" render "$meshes/spot.obj" -o "$out/spot_regions.png" --regions --view side \
  --size 256x256

# The overlay of two maps: the merged mesh on the sphere (Figure 3).
run "$tool" -q morph "$meshes/spot_small.obj" "$meshes/bunny_small.obj" -o "$work/small.glb" \
  --features paper
run "$tool" render "$work/small.glb" -o "$out/overlay.png" --sphere --wire --view front \
  --size 400x400

# A morph with features (Figures 7-10), as a sheet and a GIF.
run "$tool" -q morph "$meshes/spot.obj" "$meshes/bunny.obj" -o "$work/spot_bunny.glb" \
  --features auto --aligned
run "$tool" render "$work/spot_bunny.glb" -o "$out/spot_bunny_sheet.png" --sheet 5 --size 200x200
run "$tool" render "$work/spot_bunny.glb" -o "$out/spot_bunny.gif" --frames 32 --fps 16 \
  --size 200x200

# Without and with the feature stage on the ground-truth pair (Figure 11).
run "$tool" -q morph "$meshes/human_man.obj" "$meshes/human_woman.obj" -o "$work/human_off.glb" \
  --objective equiareal
run "$tool" -q morph "$meshes/human_man.obj" "$meshes/human_woman.obj" -o "$work/human_auto.glb" \
  --features auto
run "$tool" render "$work/human_off.glb" -o "$out/human_off_sheet.png" --sheet 5 --size 180x150 \
  --view front
run "$tool" render "$work/human_auto.glb" -o "$out/human_auto_sheet.png" --sheet 5 \
  --size 180x150 --view front

ls -la "$out"
