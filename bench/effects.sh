#!/usr/bin/env bash
# Benchmark: what each effect costs. A dynamic scene (default: the rigid one, 12 ms at
# 1e-8 s, 1.2 M steps) with everything on, then with one effect off at a time, on one
# core; best of REPEAT runs each. Usage: bench/effects.sh [BUILD_DIR] [REPEAT] [SCENE] [--set ...]
set -euo pipefail
build=${1:-build}
repeat=${2:-3}
cli="$build/bin/bearingsim"
scene=${3:-data/scenes/6208_rigid_dynamic.toml}
shift $(( $# < 3 ? $# : 3 ))
extra=("$@")  # e.g. --set time.duration=0.002 for the elastic scene
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
export OMP_NUM_THREADS=1
"$cli" run "$scene" --quiet --out "$out/warm" --set time.duration=1e-5 >/dev/null
best() {  # best loop time of $repeat runs with the given --set options
  local b=""
  for _ in $(seq "$repeat"); do
    "$cli" run "$scene" --quiet --out "$out/r" "${extra[@]}" "$@" >/dev/null
    t=$(python3 -c "import json;print(json.load(open('$out/r/summary.json'))['timing']['loop_s'])")
    b=$(python3 -c "print(min(float('$t'), float('${b:-1e9}')))")
  done
  echo "$b"
}
all=$(best)
printf "%-34s %8s s\n" "all effects on" "$all"
for effect in friction damping cage centrifugal micro_contacts electrical; do
  off=$(best --set "effects.$effect=false")
  printf "%-34s %8s s   (the effect costs %s %%)\n" "effects.$effect = false" "$off" \
    "$(python3 -c "print(round(100*($all-$off)/$off,1))")"
done
on=$(best --set effects.gravity=true)
printf "%-34s %8s s   (the effect costs %s %%)\n" "effects.gravity = true" "$on" \
  "$(python3 -c "print(round(100*($on-$all)/$all,1))")"
