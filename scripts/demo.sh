#!/usr/bin/env bash
# The README's first command: installs the dependencies, builds, and renders the demo into out/:
#  - the Cornell box reference (path tracer, 1024 spp): out/cornell-box.exr/.png/.json
#  - local versus global: the Cornell box under the classic local model (Phong shading), compared
#    with the path-traced reference (out/local-vs-global.png heat map, .json metrics), and the
#    effect ladder of the Cornell box with spheres (out/ladder/ladder.md, ladder-strip.png);
#  - out/report.html: all of it on one self-contained page (rendeq report).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
mkdir -p out
R=./build/rendeq
$R render scenes/cornell-box.json --spp 1024 -o out/cornell-box.exr --png out/cornell-box.png \
  --stats out/cornell-box.json
$R render scenes/cornell-box.json --integrator local --shading phong --spp 16 -o out/cornell-box-local.exr \
  --png out/cornell-box-local.png -q
$R compare out/cornell-box-local.exr out/cornell-box.exr --heatmap out/local-vs-global.png \
  --json out/local-vs-global.json
$R ladder scenes/cornell-box-spheres.json --ref reference/cornell-box-spheres.exr --spp 32 -o out/ladder
$R report out -o out/report.html  # everything above on one page (docs/report.md)
echo "demo written to out/: cornell-box.png (reference), local-vs-global.png, ladder/ladder-strip.png, report.html"
