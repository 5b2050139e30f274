#!/usr/bin/env bash
# The elastic bearing's whole step on 1 and 2 threads (bench_elastic: the paper's 6208 with
# its 1.7 mm housing, 35,950 particles, 500 rad/s, Fr = -6 kN), rounds alternating the
# thread counts, undamped bonds and the paper scene's bond damping (zeta = 0.05); then the
# 1 -> 2 thread ratio and the paper's full elastic case (1.2 M steps of 1e-8 s) estimated
# from the damped 2-thread time per step. Every run prints the final state's hash: all of
# one kernel must agree (the step is bit-identical for any thread count).
#
#   bench/thread_scaling.sh [BUILD_DIR] [ROUNDS] [STEPS]   (default: build 3 2000)
#
# Wall-clock figures: run it on an idle machine (docs/performance.md).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
rounds=${2:-3}
steps=${3:-2000}
cmake --build "$build" --target bench_elastic >/dev/null

for zeta in 0 0.05; do
  echo "== bench_elastic $steps steps, bond damping ratio $zeta =="
  best1=0 best2=0 hashes=""
  for ((r = 1; r <= rounds; ++r)); do
    for threads in 1 2; do
      out=$("$build/bin/bench_elastic" "$steps" 26100 "$threads" 1e-8 "$zeta")
      line=$(echo "$out" | grep '^threads')
      hashes+=" $(echo "$out" | sed -n 's/^state hash //p')"
      rate=$(echo "$line" | awk '{for (i = 1; i < NF; ++i) if ($(i + 1) == "M") print $i}')
      us=$(echo "$line" | sed -n 's/.*, \([0-9.]*\) us\/step.*/\1/p')
      echo "round $r  $line"
      if [[ $threads == 1 ]]; then
        best1=$(awk -v a="$best1" -v b="$rate" 'BEGIN { print (b > a ? b : a) }')
      else
        best2=$(awk -v a="$best2" -v b="$rate" 'BEGIN { print (b > a ? b : a) }')
        [[ $zeta == 0.05 ]] && us2=$(awk -v a="${us2:-1e300}" -v b="$us" 'BEGIN { print (b < a ? b : a) }')
      fi
    done
  done
  distinct=$(echo "$hashes" | tr ' ' '\n' | sed '/^$/d' | sort -u | wc -l)
  awk -v a="$best1" -v b="$best2" -v d="$distinct" 'BEGIN {
    printf "best: 1 thread %.1f M, 2 threads %.1f M particle-steps/s: 1 -> 2 threads %.2fx; state hashes %s\n",
           a, b, b / a, (d == 1 ? "identical" : "DIFFER") }'
done
awk -v us="$us2" 'BEGIN {
  printf "paper full elastic case (1.2 M steps, zeta = 0.05, 2 threads): %.0f us/step -> %.1f min of stepping\n",
         us, 1.2e6 * us * 1e-6 / 60 }'
