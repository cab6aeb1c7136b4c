#!/usr/bin/env bash
# CI extras, run by scripts/test.sh after ctest (docs/robustness.md):
#  1. the labelled test subset ([sanitize]: loaders, BRDFs, tiny renders) under AddressSanitizer and
#     UndefinedBehaviorSanitizer, built into build-asan/ with -DRENDEQ_SANITIZE=ON;
#  2. brief libFuzzer runs of the scene parser, the OBJ/MTL loader, the partial/checkpoint header, the
#     PLY/STL/glTF loader and the inputs of `rendeq report` (clang, build-fuzz/), with a
#     fixed -seed and -runs, on a copy of the corpora, plus every kept regression input.
# About 6 minutes on 2 cores, most of it the two builds.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh  # includes clang and libclang-rt-14-dev
JOBS="$(nproc)"

echo "== sanitizer subset (build-asan/)"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRENDEQ_SANITIZE=ON >/dev/null
cmake --build build-asan -j"$JOBS"
# Leak checking is off: TBB's and Embree's worker pools are deliberately kept alive until exit.
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir build-asan -L sanitize --output-on-failure -j"$JOBS"

echo "== fuzzing (build-fuzz/)"
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release -DRENDEQ_FUZZ=ON -DBUILD_TESTING=OFF >/dev/null
cmake --build build-fuzz -j"$JOBS" --target fuzz_scene fuzz_obj fuzz_partial fuzz_mesh fuzz_report
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for t in scene obj partial mesh report; do
  bin="build-fuzz/fuzz/fuzz_$t"
  # Regression inputs (crashes found earlier, now fixed): each must run clean.
  if compgen -G "fuzz/regressions/$t/*" >/dev/null; then
    "$bin" -runs=1 fuzz/regressions/$t/* 2>"$work/$t-regressions.log" || { cat "$work/$t-regressions.log"; exit 1; }
  fi
  mkdir -p "$work/corpus-$t"
  cp fuzz/corpus/$t/* "$work/corpus-$t/"
  runs=20000
  [ "$t" = obj ] && runs=4000  # every OBJ input builds a scene object: slower per execution
  [ "$t" = partial ] && runs=3000  # every input writes and reads an EXR file
  [ "$t" = mesh ] && runs=3000  # every input writes a mesh file and loads it through Assimp
  [ "$t" = report ] && runs=2000  # every input writes three files and a whole HTML page
  (cd "$work" && "$OLDPWD/$bin" -seed=1 -runs=$runs -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix="$work/crash-$t-" "corpus-$t" 2>"$work/$t.log") || {
    tail -50 "$work/$t.log"
    echo "fuzz_$t failed; the input is in $work (copy it to fuzz/regressions/$t/ once fixed)"
    trap - EXIT
    exit 1
  }
  grep -E "^Done|^#[0-9]+.*DONE" "$work/$t.log" | tail -1 | sed "s/^/fuzz_$t: /"
done
echo "ci-extra: sanitizer subset and fuzzing clean"
