#!/usr/bin/env bash
# Installs rendeq's build, test and plotting dependencies from Debian 12's packages.
# Idempotent: packages already present are skipped by apt-get.
set -euo pipefail
PKGS=(
  build-essential cmake pkg-config
  libembree-dev libopenexr-dev libglm-dev libtbb-dev
  catch2 nlohmann-json3-dev libtinyobjloader-dev libcli11-dev
  libassimp-dev  # PLY, STL and glTF 2.0 meshes (docs/meshes.md)
  libpng-dev libpcg-cpp-dev
  libbenchmark-dev  # bench/bsdf_bench.cpp, the BRDF cost benchmark (docs/speed.md)
  libstb-dev  # stb_image: PNG/JPEG/HDR image textures (docs/textures.md)
  libopenmpi-dev openmpi-bin
  python3 python3-matplotlib python3-numpy
  pybind11-dev python3-pybind11 python3-pytest  # the Python module (docs/python.md)
  python3-pip python3-setuptools python3-wheel  # pip install --no-build-isolation . (pyproject.toml)
  chromium  # tests/python/test_report.py: the HTML report in headless Chromium (docs/report.md)
  clang libclang-rt-14-dev  # scripts/ci-extra.sh: libFuzzer targets and their sanitizer runtimes
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
