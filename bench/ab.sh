#!/usr/bin/env bash
# Interleaved A/B of two builds of quatvk on this machine, ABBA order (a core's speed drifts
# within seconds: never compare an absolute time from another run). Per round and side: the crowd
# call (1000 × 64, 40 calls), one call's fixed cost (1 instance, 200 calls) and the batch slerp
# whole call at N = 4e6 (3 runs), from bench_crowd and bench_batch. Prints each round and the
# medians of B/A.
#   git worktree add /tmp/base BASE && cmake -S /tmp/base -B /tmp/base/build -G Ninja && \
#     ninja -C /tmp/base/build bench_crowd bench_batch
#   bench/ab.sh /tmp/base/build build 6
set -euo pipefail
a=${1:?usage: bench/ab.sh A_BUILD B_BUILD [rounds]} b=${2:?usage: bench/ab.sh A_BUILD B_BUILD [rounds]}
rounds=${3:-6}
run() {
  local c f s
  c=$("$1/bench_crowd" 1000 64 40 2>&1 | awk '/GPU serial grid model/ {print $5}')
  f=$("$1/bench_crowd" 1 64 200 2>&1 | awk '/GPU serial grid model/ {print $5}')
  s=$("$1/bench_batch" 4000000 3 2>&1 | awk '/A\/B: engine slerp, texel-buffer reads \(default\)/ {print $7}')
  echo "$c $f $s"
}
out=$(for round in $(seq 1 "$rounds"); do
  if (( round % 2 )); then order="A B"; else order="B A"; fi
  for side in $order; do
    if [ "$side" = A ]; then d=$a; else d=$b; fi
    echo "$round $side $(run "$d")"
  done
done)
echo "$out"
echo "$out" | python3 -c '
import statistics, sys
rows = {}
for line in sys.stdin:
    r, side, *v = line.split()
    rows.setdefault(r, {})[side] = [float(x) for x in v]
for i, name in enumerate(["crowd call ms", "fixed cost ms", "slerp 4e6 ms"]):
    a = [x["A"][i] for x in rows.values()]; b = [x["B"][i] for x in rows.values()]
    paired = statistics.median(x["B"][i] / x["A"][i] for x in rows.values())
    print(f"{name}: A {statistics.median(a):.3f}  B {statistics.median(b):.3f}  B/A {statistics.median(b) / statistics.median(a):.3f}  paired {paired:.3f}")
'
