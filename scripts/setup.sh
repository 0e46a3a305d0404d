#!/usr/bin/env bash
# Sets memnav up on a fresh Debian 12 machine: the system packages the C++ core builds
# against, a virtual environment in .venv, and memnav installed into it with its test
# and reference (JAX) extras. Safe to run again; it skips what is already there.
set -euo pipefail
cd "$(dirname "$0")/.."

PYTHON=${PYTHON:-python3}
APT_PACKAGES=(build-essential cmake ninja-build pkg-config python3-dev python3-venv
              libeigen3-dev libpcl-dev libgtest-dev libcereal-dev)

missing=()
for pkg in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ ! -x .venv/bin/python ]; then
  echo "setup: creating .venv with $("$PYTHON" --version)"
  "$PYTHON" -m venv .venv
fi
.venv/bin/python -m pip install --quiet --upgrade pip
echo "setup: building and installing memnav (C++ core included)"
.venv/bin/python -m pip install --quiet ".[test,reference]"
echo "setup: done. Run .venv/bin/memnav demo"
