#!/usr/bin/env bash
# Installs every build, test and demo dependency of spheremorph from Debian's packages.
# Idempotent and quick when everything is present: apt-get runs only for what is missing.
set -euo pipefail

packages=(
  g++ cmake ninja-build make pkg-config git
  libeigen3-dev libgmp-dev libtinygltf-dev nlohmann-json3-dev libstb-dev libcli11-dev
  libqhull-dev libnanoflann-dev libmetis-dev libgtest-dev libgmock-dev clang libclang-rt-14-dev
  libegl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri libpng-dev libgif-dev
  clang-format python3 python3-numpy python3-scipy
  assimp-testmodels chromium
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ $status == "install ok installed" ]] || missing+=("$p")
done

# Node.js and npm (for the glTF validator, the viewer and the demo's bunny): Debian's packages unless a
# Node.js is already installed some other way (its npm then comes with it).
if ! command -v npm >/dev/null 2>&1; then
  missing+=(nodejs npm)
fi

if ((${#missing[@]} > 0)); then
  echo "install-deps: installing ${missing[*]}" >&2
  sudo=()
  if [[ $(id -u) -ne 0 ]]; then
    command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install ${missing[*]}" >&2; exit 1; }
    sudo=(sudo)
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The Khronos glTF validator (npm package gltf-validator, the version package-lock.json pins),
# which the tests run on every GLB they write: `npm ci` only when the installed version is not
# the pinned one.
validator="$(cd "$(dirname "$0")/.." && pwd)/tools/gltf-validator"
wanted=$(node -p 'require(process.argv[1]).packages["node_modules/gltf-validator"].version' \
  "$validator/package-lock.json")
installed=$(node -p 'require(process.argv[1]).version' \
  "$validator/node_modules/gltf-validator/package.json" 2>/dev/null || true)
if [[ $installed != "$wanted" ]]; then
  echo "install-deps: installing the npm package gltf-validator $wanted in $validator" >&2
  (cd "$validator" && npm ci --no-audit --no-fund --silent)
fi

# The web viewer's three.js and the playwright-core that drives chromium in its test (the versions
# viewer/package-lock.json pins): `npm ci` only when an installed version is not the pinned one.
viewer="$(cd "$(dirname "$0")/.." && pwd)/viewer"
for pkg in three playwright-core; do
  wanted=$(node -p 'require(process.argv[1]).packages["node_modules/" + process.argv[2]].version' \
    "$viewer/package-lock.json" "$pkg")
  installed=$(node -p 'require(process.argv[1]).version' \
    "$viewer/node_modules/$pkg/package.json" 2>/dev/null || true)
  if [[ $installed != "$wanted" ]]; then
    echo "install-deps: installing the viewer's npm packages in $viewer" >&2
    (cd "$viewer" && npm ci --no-audit --no-fund --silent)
    break
  fi
done
