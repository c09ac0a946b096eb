#!/usr/bin/env bash
# Installs every build, test and demo dependency of spheremorph from Debian's packages.
# Idempotent and quick when everything is present: apt-get runs only for what is missing.
set -euo pipefail

packages=(
  g++ cmake ninja-build make pkg-config git
  libeigen3-dev libgmp-dev libtinygltf-dev nlohmann-json3-dev libstb-dev libcli11-dev
  libgtest-dev libgmock-dev clang libclang-rt-14-dev
  clang-format python3
  assimp-testmodels
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ $status == "install ok installed" ]] || missing+=("$p")
done

# Node.js and npm (for the glTF validator and the demo's bunny): Debian's packages unless a
# Node.js is already installed some other way (its npm then comes with it).
if ! command -v npm >/dev/null 2>&1; then
  missing+=(nodejs npm)
fi

if ((${#missing[@]} == 0)); then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
sudo=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install ${missing[*]}" >&2; exit 1; }
  sudo=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
