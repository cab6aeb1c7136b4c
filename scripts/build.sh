#!/usr/bin/env bash
# Installs the dependencies (Debian 12 packages), builds rendeq (Release) into build/ and installs its
# Python package for Debian's python3 with pip (pyproject.toml; into /usr/local, the administrator's
# site directory, not dpkg's; docs/python.md, "Installing").
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
# The path file earlier versions wrote there instead, which named build/python.
$SUDO rm -f "$(/usr/bin/python3 -c 'import site; print(site.getsitepackages()[0])')/rendeq.pth"
# From build/ as configured above (setup.py, RENDEQ_CMAKE_BUILD): the library is not built twice.
$SUDO env RENDEQ_CMAKE_BUILD="$PWD/build" /usr/bin/python3 -m pip install --no-build-isolation --break-system-packages --no-deps --quiet .
(cd / && /usr/bin/python3 -c "import rendeq") || { echo "build.sh: python3 cannot import rendeq" >&2; exit 1; }
