#!/usr/bin/env bash
# Benchmark: what each effect costs. A dynamic scene (default: the rigid one, 12 ms at
# 1e-8 s, 1.2 M steps) with everything on, then with one effect off at a time, on one
# core. The configurations run round-robin, REPEAT rounds, and each keeps its best loop
# time: this machine's speed drifts by tens of percent over minutes, and interleaving
# puts every configuration through the same drifts.
# Usage: bench/effects.sh [BUILD_DIR] [REPEAT] [SCENE] [--set ...]
# EFFECTS="friction ... stress" chooses the effects turned off one at a time.
set -euo pipefail
build=${1:-build}
repeat=${2:-5}
cli="$build/bin/bearingsim"
scene=${3:-data/scenes/6208_rigid_dynamic.toml}
shift $(($# < 3 ? $# : 3))
extra=("$@") # e.g. --set time.duration=0.0002 for the elastic scene
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
export OMP_NUM_THREADS=1
"$cli" run "$scene" --quiet --out "$out/warm" --set time.duration=1e-5 >/dev/null
configs=("all effects on|")
for effect in ${EFFECTS:-friction damping cage centrifugal micro_contacts electrical}; do
  configs+=("effects.$effect = false|effects.$effect=false")
done
configs+=("effects.gravity = true|effects.gravity=true")
declare -A best
for _ in $(seq "$repeat"); do
  for c in "${configs[@]}"; do
    label=${c%%|*}
    set_arg=${c#*|}
    args=()
    [[ -n $set_arg ]] && args=(--set "$set_arg")
    "$cli" run "$scene" --quiet --out "$out/r" "${extra[@]}" "${args[@]}" >/dev/null
    t=$(python3 -c "import json;print(json.load(open('$out/r/summary.json'))['timing']['loop_s'])")
    best[$label]=$(python3 -c "print(min(float('$t'), float('${best[$label]:-1e9}')))")
  done
done
all=${best["all effects on"]}
for c in "${configs[@]}"; do
  label=${c%%|*}
  t=${best[$label]}
  if [[ $label == "all effects on" ]]; then
    printf "%-34s %8.3f s\n" "$label" "$t"
  elif [[ $label == *"= true" ]]; then
    printf "%-34s %8.3f s   (the effect costs %s %%)\n" "$label" "$t" \
      "$(python3 -c "print(round(100*($t-$all)/$all,1))")"
  else
    printf "%-34s %8.3f s   (the effect costs %s %%)\n" "$label" "$t" \
      "$(python3 -c "print(round(100*($all-$t)/$t,1))")"
  fi
done
