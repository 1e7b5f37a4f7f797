#!/usr/bin/env bash
# Runs each libFuzzer harness of a fuzz build (-DQUATVK_FUZZ=ON, clang) for RUNS executions on a
# copy of its seed corpus (tests/fuzz/corpus/<harness>), after replaying the minimized inputs of
# crashes found before (tests/fuzz/regressions/<harness>, each a fixed bug). Prints one line per
# harness with the executions run; exits non-zero on the first crash, leak, sanitizer report or
# timeout (libFuzzer writes the input as crash-*/leak-*/timeout-* in the current folder).
#
# The glTF seeds include a skinned bar of our own (skinned_float.gltf) and what gltfpack 0.18 makes
# of it: `gltfpack -i skinned_float.gltf -o skinned_quantized.glb` and `… -cc` (meshopt + filters);
# a skinned and morphed triangle (skinned_morph.gltf: 8 influences, a sparse quantized delta, a
# CUBICSPLINE weights channel; its .qvk is `quatvk build` of it) and four malformed variants of it
# (target and weight counts, a joint out of range, zero-sum weights, a NaN delta), which
# tests/import/test_morph_import.cpp checks are refused as they should be.
#
# The assimp seeds are not files but the byte descriptions of aiScenes that fuzz_assimp.cpp builds
# (its header gives the grammar), each mirroring a real file of assimp-testmodels: a BVH chain
# (bvh_chain.bin), an FBX skin with pivot helpers and unit and axis metadata (fbx_pivot_skin.bin),
# a Collada skin with a morph target and its weights channel (collada_morph.bin), and a .x skin
# written in the harness's hostile grammar, its faults all off (x_hostile.bin), whose mutations
# reach null arrays, null entries and a node reached twice.
#
#   tests/fuzz/run.sh BUILD [RUNS]     CI (.ci/hardening): RUNS = 20000; long runs: 1000000
set -euo pipefail
build=${1:?usage: tests/fuzz/run.sh BUILD [RUNS]}
runs=${2:-20000}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
declare -A max_len=([gltf]=65536 [qvk]=65536 [numbers]=256 [assimp]=4096)
harnesses=(gltf qvk numbers)
# fuzz_assimp is built where the assimp importer is (QUATVK_ASSIMP).
if [[ -x "$build/tests/fuzz/fuzz_assimp" ]]; then
  harnesses+=(assimp)
else
  echo "fuzz_assimp: not built (QUATVK_ASSIMP is off), skipped"
fi
for h in "${harnesses[@]}"; do
  exe="$build/tests/fuzz/fuzz_$h"
  mkdir -p "$work/$h"
  cp "$here/corpus/$h"/* "$work/$h/"
  if compgen -G "$here/regressions/$h/*" > /dev/null; then
    "$exe" -runs=1 "$here/regressions/$h"/* > "$work/$h.regressions.log" 2>&1 ||
      { cat "$work/$h.regressions.log"; echo "fuzz_$h: a regression input fails again" >&2; exit 1; }
  fi
  start=$(date +%s)
  if ! "$exe" -runs="$runs" -max_len="${max_len[$h]}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
       "$work/$h" > "$work/$h.log" 2>&1; then
    tail -n 60 "$work/$h.log"
    echo "fuzz_$h: FAILED (input saved in the current folder)" >&2
    exit 1
  fi
  executed=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$work/$h.log" | grep -o '[0-9]*$' || echo "?")
  echo "fuzz_$h: $executed executions, no crash ($(( $(date +%s) - start )) s; corpus $(ls "$work/$h" | wc -l) inputs)"
done
