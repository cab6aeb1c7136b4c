#!/usr/bin/env bash
# Renders the high-sample references in reference/ and records how each was made.
# Usage: scripts/make-references.sh [scene-name ...]   (default: all shipped scenes)
set -euo pipefail
cd "$(dirname "$0")/.."
# Sobol sampler (the default). Where an estimated relative RMSE of 0.5 % is within reach in minutes
# (TARGET), render to it (--spp is then the most); elsewhere a fixed spp. The spp reached is
# recorded, so `--spp N` with the same seed reproduces the reference bit for bit.
declare -A SPP=([cornell-box]=65536 [cornell-box-spheres]=65536 [shininess-sweep]=65536 [furnace]=65536 [sky]=16384
                [cornell-box-glass]=131072)
declare -A TARGET=([cornell-box]=0.005 [furnace]=0.005 [sky]=0.005 [cornell-box-glass]=0.005 [cornell-box-spheres]=0.005
                   [shininess-sweep]=0.005)
# A time cap in seconds (--time: stop after the pass that passes it) where the target may be out of reach.
declare -A TIME=([cornell-box-spheres]=3000 [shininess-sweep]=4800)
# The estimator with the lower MSE x time there (measured: docs/accuracy.md, "References"); default path.
declare -A INTEGRATOR=([cornell-box-spheres]=bdpt)
SEED=1000003
RENDEQ="${RENDEQ:-./build/rendeq}"  # another build's binary: RENDEQ=build-x/rendeq COMMIT=abc1234 scripts/make-references.sh
OUT="${OUT:-reference}"  # elsewhere first (OUT=/tmp/refs), to check before replacing the tracked ones
names=("$@")
[ ${#names[@]} -eq 0 ] && names=(cornell-box cornell-box-spheres shininess-sweep furnace sky cornell-box-glass)
# The commit the binary was built from: HEAD's, unless RENDEQ is another build (then say COMMIT=...).
commit="${COMMIT:-$(git rev-parse --short HEAD)}"
[ -z "${COMMIT:-}" ] && [ -n "$(git status --porcelain -- src include)" ] && commit="$commit+dirty"
for n in "${names[@]}"; do
  cmd=("$RENDEQ" render "scenes/$n.json" --spp "${SPP[$n]}" --seed "$SEED" --sampler sobol --variance --quiet
       --integrator "${INTEGRATOR[$n]:-path}"
       -o "$OUT/$n.exr" --png "$OUT/$n.png" --stats "$OUT/$n.stats.json")
  [ -n "${TARGET[$n]:-}" ] && cmd+=(--target-error "${TARGET[$n]}")
  [ -n "${TIME[$n]:-}" ] && cmd+=(--time "${TIME[$n]}")
  echo "${cmd[*]}"
  "${cmd[@]}"
  /usr/bin/python3 - "$n" "${SPP[$n]}" "$SEED" "$commit" "${cmd[*]}" "$OUT" <<'PY'
import json, sys
n, spp, seed, commit, cmd, out = sys.argv[1:]
stats = json.load(open(f"{out}/{n}.stats.json"))
json.dump({"scene": f"scenes/{n}.json", "spp": stats["spp"], "seed": int(seed), "sampler": stats["sampler"],
           "integrator": stats.get("integrator", "path"),
           "commit": commit, "command": cmd, "seconds": stats["seconds"],
           "estimated_relative_rmse": stats["estimated_relative_rmse"]}, open(f"{out}/{n}.json", "w"), indent=2)
PY
  rm -f "$OUT/$n.stats.json"
done
