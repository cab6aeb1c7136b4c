#!/usr/bin/env bash
# Makes `python3 -c "import rendeq"` work for Debian's python3 (docs/python.md, "Installing"): writes
# rendeq.pth into its site directory for local installs (/usr/local/lib/python3.11/dist-packages,
# the one Debian leaves to the administrator, not dpkg), naming BUILD/python, where the build puts the
# package. A path file, not a copy: every rebuild is what python3 imports, and nothing goes stale.
# Usage: scripts/install-python.sh [BUILD] (default build/).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="$(cd "${1:-build}" && pwd)"
PY=/usr/bin/python3
if [ ! -d "$BUILD_DIR/python/rendeq" ]; then
  echo "install-python.sh: $BUILD_DIR/python/rendeq does not exist (pybind11 missing at configure time?)" >&2
  exit 1
fi
SITE="$($PY -c 'import site; print(site.getsitepackages()[0])')"
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
$SUDO mkdir -p "$SITE"
echo "$BUILD_DIR/python" | $SUDO tee "$SITE/rendeq.pth" > /dev/null
$PY -c "import rendeq" || { echo "install-python.sh: $PY cannot import rendeq from $BUILD_DIR/python" >&2; exit 1; }
echo "rendeq Python module: $SITE/rendeq.pth -> $BUILD_DIR/python"
