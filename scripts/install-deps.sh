#!/usr/bin/env bash
# Install the Debian packages the build (and, with "test", the tests) need,
# only those missing. Runs apt-get as root (or through sudo). Safe to call
# on every make: it does nothing when everything is there.
#   scripts/install-deps.sh         the build: libraries and tools
#   scripts/install-deps.sh test    + cmocka, and the hardware-in-loop VM
#                                   (QEMU, Debian's kernel, busybox, can-utils),
#                                   canmatrix, a JDK and LCM's Java library
#                                   (the Java decode of the status)
set -euo pipefail
PKGS=(gcc g++ make libc6-dev pkg-config libeigen3-dev libinih-dev libglpk-dev libode-dev
      liblcm-dev liblcm-bin)
if [ "${1:-}" = test ]; then
  PKGS+=(libcmocka-dev can-utils iproute2 kmod cpio busybox-static qemu-system-x86 linux-image-amd64
         python3-canmatrix liblcm-java libjchart2d-java default-jdk-headless)
fi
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
