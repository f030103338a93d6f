#!/usr/bin/env bash
# Installs the Debian 12 packages vibrobed needs (as root), or says which are missing.
set -euo pipefail
packages=(build-essential cmake ninja-build pkg-config libeigen3-dev libtomlplusplus-dev libcli11-dev
          libfmt-dev libgtest-dev libstb-dev libosmesa6-dev libglfw3-dev libimgui-dev ffmpeg xvfb xauth)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
if [ "$(id -u)" -ne 0 ]; then
  echo "vibrobed: missing Debian packages: ${missing[*]}" >&2
  echo "vibrobed: run as root, or install them with: sudo apt-get install ${missing[*]}" >&2
  exit 1
fi
echo "vibrobed: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
