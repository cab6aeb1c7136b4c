#!/usr/bin/env bash
# ctest "pip_install" (docs/python.md, "Installing"): `python3 -m pip install --no-build-isolation
# --prefix P` of the package (pyproject.toml, setup.py) from a copy of the files pip reads, with
# RENDEQ_CMAKE_BUILD naming this build (as scripts/build.sh does, so nothing is compiled again), then
# `import rendeq` from another directory: the package, its module and its own bin/rendeq come from P.
# Usage: pip_install_test.sh BUILD SOURCE. Everything it writes is inside its temporary directory
# (pip's cache off, no network: --no-index).
set -euo pipefail
BUILD="$1"
SOURCE="$2"
TMP="$(mktemp -d "${TMPDIR:-/tmp}/rendeq-pip-XXXXXX")"
trap 'rm -rf "$TMP"' EXIT
fail() { echo "pip_install_test: $*" >&2; exit 1; }

SRC="$TMP/src"
mkdir -p "$SRC/src/python/rendeq"
cp "$SOURCE/pyproject.toml" "$SOURCE/setup.py" "$SOURCE/CMakeLists.txt" "$SRC/"
cp "$SOURCE"/src/python/rendeq/*.py "$SRC/src/python/rendeq/"
P="$TMP/prefix"
RENDEQ_CMAKE_BUILD="$BUILD" HOME="$TMP" TMPDIR="$TMP" /usr/bin/python3 -m pip install --no-build-isolation --no-deps --no-index \
  --no-cache-dir --quiet --prefix "$P" "$SRC" > "$TMP/pip.log" 2>&1 || { cat "$TMP/pip.log" >&2; fail "pip install failed"; }
# Debian's pip puts --prefix installs in P/local/lib/python3.X/dist-packages, others in
# P/lib/python3.X/site-packages: wherever the package landed under P.
PKG="$(find "$P" -type d -name rendeq -path '*-packages/rendeq' | head -n 1)"
[ -n "$PKG" ] || fail "no package rendeq under $P"
SITE="$(dirname "$PKG")"
cd "$TMP"
PYTHONPATH="$SITE" /usr/bin/python3 - "$P" "$SOURCE/scenes/cornell-box.json" <<'PY' || fail "the installed package does not work"
import os, sys
import rendeq
prefix, scene = sys.argv[1], sys.argv[2]
assert rendeq.__file__.startswith(prefix), rendeq.__file__
assert rendeq._rendeq.__file__.startswith(prefix), rendeq._rendeq.__file__
exe = os.path.join(os.path.dirname(rendeq.__file__), "bin", "rendeq")
assert os.access(exe, os.X_OK), exe
r = rendeq.render(scene, spp=1)
assert r.image.shape == (256, 256, 3), r.image.shape
print("ok", rendeq.__file__)
PY
echo "pip_install_test: ok (installed under $P, imported and rendered from $TMP)"
