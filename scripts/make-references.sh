#!/usr/bin/env bash
# Renders the high-sample references in reference/ and records how each was made.
# Usage: scripts/make-references.sh [scene-name ...]   (default: all shipped scenes)
set -euo pipefail
cd "$(dirname "$0")/.."
# Sobol sampler (the default). Where an estimated relative RMSE of 0.5 % is within reach in minutes
# (TARGET), render to it (--spp is then the most); elsewhere a fixed spp. The spp reached is
# recorded, so `--spp N` with the same seed reproduces the reference bit for bit.
declare -A SPP=([cornell-box]=65536 [cornell-box-spheres]=8192 [shininess-sweep]=4096 [furnace]=65536 [sky]=16384)
declare -A TARGET=([cornell-box]=0.005 [furnace]=0.005 [sky]=0.005)
SEED=1000003
RENDEQ="${RENDEQ:-./build/rendeq}"  # another build's binary: RENDEQ=build-x/rendeq scripts/make-references.sh
names=("$@")
[ ${#names[@]} -eq 0 ] && names=(cornell-box cornell-box-spheres shininess-sweep furnace sky)
commit=$(git rev-parse --short HEAD)
[ -n "$(git status --porcelain -- src include)" ] && commit="$commit+dirty"
for n in "${names[@]}"; do
  cmd=("$RENDEQ" render "scenes/$n.json" --spp "${SPP[$n]}" --seed "$SEED" --sampler sobol --variance --quiet
       -o "reference/$n.exr" --png "reference/$n.png" --stats "reference/$n.stats.json")
  [ -n "${TARGET[$n]:-}" ] && cmd+=(--target-error "${TARGET[$n]}")
  echo "${cmd[*]}"
  "${cmd[@]}"
  /usr/bin/python3 - "$n" "${SPP[$n]}" "$SEED" "$commit" "${cmd[*]}" <<'PY'
import json, sys
n, spp, seed, commit, cmd = sys.argv[1:]
stats = json.load(open(f"reference/{n}.stats.json"))
json.dump({"scene": f"scenes/{n}.json", "spp": stats["spp"], "seed": int(seed), "sampler": stats["sampler"],
           "commit": commit, "command": cmd, "seconds": stats["seconds"],
           "estimated_relative_rmse": stats["estimated_relative_rmse"]}, open(f"reference/{n}.json", "w"), indent=2)
PY
  rm -f "reference/$n.stats.json"
done
