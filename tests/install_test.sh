#!/usr/bin/env bash
# ctest "install" (docs/python.md, "Installing"): `cmake --install BUILD --prefix P` into a temporary
# prefix gives a P/bin/rendeq that renders a scene and runs a convergence study whose plot lands in a
# directory with a quote and a space in its name, with the plot script installed beside it
# (P/share/rendeq/scripts), not the source tree's: without it, converge fails loudly.
# Usage: install_test.sh BUILD SOURCE. Everything it writes is inside its temporary directory.
set -euo pipefail
BUILD="$1"
SOURCE="$2"
TMP="$(mktemp -d "${TMPDIR:-/tmp}/rendeq-install-XXXXXX")"
trap 'rm -rf "$TMP"' EXIT
fail() { echo "install_test: $*" >&2; exit 1; }

P="$TMP/prefix"
cmake --install "$BUILD" --prefix "$P" > "$TMP/install.log"
[ -x "$P/bin/rendeq" ] || fail "no $P/bin/rendeq"
for s in plot_convergence.py plot_ladder.py; do
  [ -f "$P/share/rendeq/scripts/$s" ] || fail "no $P/share/rendeq/scripts/$s"
done
# Nothing but the binary and its data: no sources, no build tree.
extra="$(cd "$P" && find . -type f | grep -v -e '^./bin/rendeq$' -e '^./share/rendeq/scripts/plot_[a-z]*\.py$' || true)"
[ -z "$extra" ] || fail "unexpected files installed: $extra"

# A render (the scene is read where it is: scenes are inputs, not part of the install).
cd "$TMP"
"$P/bin/rendeq" render "$SOURCE/scenes/cornell-box.json" --resolution 16x16 --spp 2 -q -o "$TMP/box.exr"
[ -s "$TMP/box.exr" ] || fail "render wrote no $TMP/box.exr"

# A study written under a directory whose name has a quote and a space: the plot must be there.
OUT="$TMP/it's a dir/study"
mkdir -p "$TMP/it's a dir"
STUDY=("$P/bin/rendeq" converge "$SOURCE/scenes/cornell-box.json" --resolution 16x16 --max-spp 4 --ref-spp 16
       --no-local -o "$OUT")
"${STUDY[@]}" > "$TMP/converge.log" 2>&1 || { cat "$TMP/converge.log" >&2; fail "converge failed"; }
[ -s "$OUT/convergence.png" ] || { cat "$TMP/converge.log" >&2; fail "converge exited 0 without $OUT/convergence.png"; }

# Without its installed plot script the installed binary fails (exit 1) and names the script: it does
# not fall back on the source tree.
rm "$P/share/rendeq/scripts/plot_convergence.py"
rm -rf "$OUT"
set +e
"${STUDY[@]}" > "$TMP/converge2.log" 2>&1
rc=$?
set -e
[ "$rc" -eq 1 ] || { cat "$TMP/converge2.log" >&2; fail "converge without its plot script exited $rc, not 1"; }
grep -q "the plot was not made: .*$P/share/rendeq/scripts/plot_convergence.py exited with status" "$TMP/converge2.log" ||
  { cat "$TMP/converge2.log" >&2; fail "converge's message does not name the installed script and its status"; }
echo "install_test: ok ($P/bin/rendeq rendered, plotted under '$OUT', and failed loudly without its script)"
