#!/bin/sh
# An outer-race spall in the elastic 6208 (docs/studies.md): the spall run and its healthy twin
# (the same scene without the [[defects]] entry) side by side, one thread each, then the spall
# run diagnosed against the twin (`bearingsim diagnose --baseline`: the impact rule of
# docs/model.md §11.3). 40 ms: 10 ball passes over the spall in the window (27 ms gave 7,
# which even all in phase reach only p = 4.9e-4, at the rule's edge of 5e-4).
# Usage: bench/elastic_spall.sh BUILD_DIR [OUT_DIR] [extra --set ...]
# NICE=19 runs them at the lowest priority (a shared machine).
set -e
build=${1:?usage: bench/elastic_spall.sh BUILD_DIR [OUT_DIR]}
out=${2:-out/elastic_spall}
shift 2 || shift $#
here=$(dirname "$0")
export OMP_WAIT_POLICY=passive OMP_NUM_THREADS=1
mkdir -p "$out"
sed '/^\[\[defects\]\]/,$d' "$here/elastic_spall.toml" > "$out/healthy.toml"
nice -n "${NICE:-0}" "$build/bin/bearingsim" run "$out/healthy.toml" --out "$out/healthy" \
  --overwrite --quiet "$@" &
twin=$!
nice -n "${NICE:-0}" "$build/bin/bearingsim" run "$here/elastic_spall.toml" --out "$out/spall" \
  --overwrite --quiet "$@"
wait $twin
for run in spall healthy; do
  /usr/bin/python3 - "$out/$run/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
d = s["diagnosis"]
print(sys.argv[1], "(plain rule) detected:", d["detected"], "resolution",
      round(d["resolution_hz"], 1), "Hz", "wall", round(s["timing"]["wall_s"]), "s")
for name in ("BSF", "2xBSF", "BPFO"):
    l = d["lines"][name]
    print("  ", name, l["status"], round(l.get("measured_hz", 0), 1), "Hz",
          round(l.get("snr_db", 0), 1), "dB")
PY
done
"$build/bin/bearingsim" diagnose "$out/spall" --baseline "$out/healthy"
