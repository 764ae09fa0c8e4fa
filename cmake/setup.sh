#!/usr/bin/env bash
# shadelab set-up: installs the Debian packages listed in cmake/debian-packages.txt that are
# missing (as root, or through sudo), then configures and builds into build/.
# Safe to run again: it installs nothing that is there and rebuilds only what changed.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${SHADELAB_BUILD_DIR:-$root/build}

mapfile -t wanted < <(sed -e 's/#.*//' -e 's/[[:space:]]//g' "$root/cmake/debian-packages.txt" | grep -v '^$')
missing=()
for package in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q 'install ok installed' \
        || missing+=("$package")
done
if [ ${#missing[@]} -gt 0 ]; then
    echo "setup: installing ${missing[*]}" >&2
    sudo=()
    if [ "$(id -u)" -ne 0 ]; then
        command -v sudo >/dev/null || { echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
        sudo=(sudo)
    fi
    export DEBIAN_FRONTEND=noninteractive
    "${sudo[@]}" apt-get update -q >&2
    "${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}" >&2
fi

generator=()
command -v ninja >/dev/null && [ ! -f "$build/CMakeCache.txt" ] && generator=(-G Ninja)
cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE="${SHADELAB_BUILD_TYPE:-Release}" >&2
cmake --build "$build" --parallel "$(nproc)" >&2
