#!/usr/bin/env bash
# Installs every build and test dependency of carom from Debian packages. Idempotent.
set -euo pipefail
PKGS=(build-essential cmake pkg-config
      libeigen3-dev catch2 nlohmann-json3-dev libcli11-dev libbenchmark-dev libmuparser-dev
      libosmesa6-dev zlib1g-dev libglm-dev libstb-dev fonts-dejavu-core
      ffmpeg   # carom render --video
      pybind11-dev python3-dev python3-numpy  # the carom Python module
      python3-pytest python3-nbclient python3-ipykernel python3-nbformat)  # its tests and notebook
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "setup: installing ${missing[*]}" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi
echo "setup: all dependencies present" >&2
