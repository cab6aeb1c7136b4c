#!/usr/bin/env bash
# Installs the dependencies (Debian 12 packages), builds rendeq (Release) into build/ and puts its
# Python module on Debian's python3 path (scripts/install-python.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
bash scripts/install-python.sh build  # import rendeq for Debian's python3 (docs/python.md)
