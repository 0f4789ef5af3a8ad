#!/usr/bin/env bash
# Installs every system dependency of libsalamander from Debian's packages.
# Idempotent and non-interactive; safe to run on every build.
set -euo pipefail

PKGS=(
  build-essential cmake ninja-build pkg-config
  libsimbody-dev libsundials-dev libeigen3-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev
  liblcm-dev liblcm-bin liblcm-java libjchart2d-java default-jdk-headless default-jre
  python3 python3-numpy python3-matplotlib python3-venv
  xvfb xauth iproute2 util-linux procps
  clang-14 libclang-rt-14-dev
  valgrind
)

missing=()
for p in "${PKGS[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PKGS[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
