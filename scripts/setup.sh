#!/usr/bin/env bash
# Sets memnav up on a fresh Debian 12 machine: the system packages the C++ core builds
# against, a virtual environment in .venv, the camera branch's torch, torchvision and
# ultralytics, and memnav installed into it with its test and reference (JAX) extras.
# Safe to run again; it skips what is already there.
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
# A fresh install needs about 7 GB in .venv, torch's CUDA build being most of it. pip's
# cache would keep a second copy of every wheel it downloads, so it is left off.
export PIP_NO_CACHE_DIR=1
free_gb=$(df -Pk . | awk 'NR == 2 { printf "%d", $4 / 1048576 }')
if ! .venv/bin/python -c "import torch" 2>/dev/null && [ "$free_gb" -lt 8 ]; then
  echo "setup: warning: ${free_gb} GB free here; installing torch needs about 7 GB" >&2
fi
.venv/bin/python -m pip install --quiet --upgrade pip

# The YOLO segmenter (camera branch). Installed by hand, on purpose:
# - torch and torchvision must be a pair built together: PyPI's torchvision does not
#   import beside a CPU-only torch ("operator torchvision::nms does not exist"), and a bare
#   `torch` requirement pulls whatever build the index prefers. MEMNAV_TORCH overrides the
#   pair, e.g. NVIDIA's JetPack wheels on a Jetson.
# - ultralytics asks for opencv-python, the GUI build, which needs libGL on a headless
#   machine; opencv-python-headless provides the same cv2. So ultralytics goes in without
#   its dependencies, and they are listed here instead.
# Importing ultralytics writes a settings file: keep it out of the user's home, offline.
export YOLO_OFFLINE=1 YOLO_CONFIG_DIR="${TMPDIR:-/tmp}/memnav-ultralytics"
if ! .venv/bin/python -c "import torch, torchvision, ultralytics, cv2" 2>/dev/null; then
  case "$(uname -m)" in
    x86_64) default_torch="torch==2.14.1 torchvision==0.29.1" ;;
    aarch64) default_torch="torch==2.9.1 torchvision==0.24.1" ;;
    *) default_torch="torch torchvision" ;;
  esac
  echo "setup: installing ${MEMNAV_TORCH:-$default_torch} and ultralytics (YOLO segmentation)"
  # shellcheck disable=SC2086  # the pair is two words on purpose
  .venv/bin/python -m pip install --quiet ${MEMNAV_TORCH:-$default_torch}
  .venv/bin/python -m pip install --quiet --no-deps "ultralytics==8.4.190"
  echo "setup: (pip may say ultralytics wants opencv-python, nvidia-ml-py and ultralytics-platform: expected;"
  echo "setup:  opencv-python-headless stands in for the first, the others are optional)"
  .venv/bin/python -m pip install --quiet numpy opencv-python-headless pillow requests psutil polars pyyaml matplotlib \
    "ultralytics-thop>=2.2.3"
  .venv/bin/python -c "import torch, torchvision, ultralytics, cv2" || {
    echo "setup: torch, torchvision and ultralytics do not import together; set MEMNAV_TORCH to a matching pair" >&2
    exit 1
  }
fi
echo "setup: building and installing memnav (C++ core included)"
.venv/bin/python -m pip install --quiet ".[test,reference,baselines]"
echo "setup: done. Run .venv/bin/memnav demo"
