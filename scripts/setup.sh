#!/usr/bin/env bash
# Installs every system dependency of libsalamander from Debian's packages.
# Idempotent and non-interactive; safe to run on every build. Then makes (or checks) the Python
# venv of the figures and Python tests, at ${SALAMANDER_VENV:-$HOME/.local/share/salamander/venv}.
set -euo pipefail

PKGS=(
  build-essential cmake ninja-build pkg-config
  libsimbody-dev libsundials-dev libeigen3-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev
  liblcm-dev liblcm-bin liblcm-java libjchart2d-java default-jdk-headless default-jre
  python3 python3-dev python3-numpy python3-matplotlib python3-venv python3-pytest python3-yaml pybind11-dev
  xvfb xauth iproute2 util-linux procps
  clang-14 libclang-rt-14-dev
  valgrind
  libode-dev
)

missing=()
for p in "${PKGS[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PKGS[@]} packages present"
else
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The Python venv of salamander-plot and the Python tests (docs/figures.md): Debian's python3
# with --system-site-packages (python3-numpy, python3-matplotlib) plus PyPI's `lcm` wheel (Debian
# has no python3-lcm). Made as the calling user, not with sudo. The build finds it through the
# CMake cache variable SALAMANDER_PLOT_PYTHON (default: this venv's bin/python).
VENV=${SALAMANDER_VENV:-$HOME/.local/share/salamander/venv}
if [ ! -x "$VENV/bin/python" ] || ! "$VENV/bin/python" -c 'import numpy' 2>/dev/null; then
  if [ -e "$VENV" ] && [ ! -f "$VENV/pyvenv.cfg" ] && [ -n "$(ls -A "$VENV" 2>/dev/null)" ]; then
    echo "setup: $VENV exists and is not a Python venv; set SALAMANDER_VENV to another folder" >&2
    exit 1
  fi
  echo "setup: creating the Python venv $VENV"
  mkdir -p "$(dirname "$VENV")"
  /usr/bin/python3 -m venv --clear --system-site-packages "$VENV"
fi
if "$VENV/bin/python" -c 'import lcm, sys; sys.exit(0 if hasattr(lcm, "EventLog") else 1)' 2>/dev/null; then
  echo "setup: Python venv $VENV has lcm"
else
  echo "setup: pip install lcm into $VENV"
  "$VENV/bin/python" -m pip install --disable-pip-version-check -q --retries 2 --timeout 30 lcm
fi
# Gymnasium for salamander.gym (docs/python.md); major version 1 (its API since 0.26).
if "$VENV/bin/python" -c 'import gymnasium, sys; sys.exit(0 if gymnasium.__version__.split(".")[0] == "1" else 1)' 2>/dev/null; then
  echo "setup: Python venv $VENV has gymnasium"
else
  echo "setup: pip install gymnasium into $VENV"
  "$VENV/bin/python" -m pip install --disable-pip-version-check -q --retries 2 --timeout 30 "gymnasium>=1.0,<2"
fi
"$VENV/bin/python" -c 'import numpy, matplotlib, lcm, gymnasium, pytest; lcm.EventLog' ||
  { echo "setup: $VENV/bin/python cannot import numpy, matplotlib, lcm, gymnasium and pytest" >&2; exit 1; }
echo "setup: done (Python venv: $VENV)"
