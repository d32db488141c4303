#!/usr/bin/env bash
# Install the Debian packages the build and tests need, only those missing.
# Runs apt-get as root (or through sudo). Safe to call on every make.
set -euo pipefail
PKGS=(gcc g++ make libc6-dev pkg-config libcmocka-dev libeigen3-dev libinih-dev libglpk-dev)
if [ -n "${FSA_EXTRA_PKGS:-}" ]; then read -r -a extra <<<"$FSA_EXTRA_PKGS"; PKGS+=("${extra[@]}"); fi
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install-deps: installing ${missing[*]}"
SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
