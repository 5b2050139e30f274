#!/usr/bin/env bash
# Benchmark: the paper's full rigid dynamic case (26,119 elements, 12 ms at dt = 1e-8 s,
# 1.2 million steps) on one core, mechanics alone and with the electrical coupling, with
# its peak memory. Usage: bench/rigid_dynamic.sh [BUILD_DIR]   (default: build)
# The packing is generated (and cached) by a first, untimed run.
set -euo pipefail
build=${1:-build}
cli="$build/bin/bearingsim"
scene=data/scenes/6208_rigid_dynamic.toml
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
export OMP_NUM_THREADS=1
"$cli" run "$scene" --quiet --out "$out/warm" --set time.duration=1e-5 >/dev/null
report() {
  python3 - "$1" "$2" <<'PY'
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))
t, e = s["timing"], s.get("electrical", {})
print(f"{sys.argv[2]:<28} steps {s['time']['steps']:>9}  loop {t['loop_s']:7.2f} s  wall {t['wall_s']:7.2f} s  "
      f"{t['element_steps_per_s']/1e9:6.2f} G element-steps/s  peak RSS {s['memory']['peak_rss_mb']:6.1f} MB"
      + (f"  R_mean {e['R_mean_ohm']:.4g} ohm ({e['samples']} samples)" if e else ""))
PY
}
"$cli" run "$scene" --quiet --out "$out/mech" --set effects.electrical=false --set effects.micro_contacts=false
report "$out/mech" "mechanics only"
"$cli" run "$scene" --quiet --out "$out/coupled" --set effects.micro_contacts=false
report "$out/coupled" "coupled (native, 50 kHz)"
"$cli" run "$scene" --quiet --out "$out/full"
report "$out/full" "coupled + micro-contact list"
