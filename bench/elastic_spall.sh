#!/bin/sh
# An outer-race spall in the elastic 6208 (docs/studies.md): the run and its healthy twin
# (the same scene without the [[defects]] entry), each diagnosed by the plain rule.
# Usage: bench/elastic_spall.sh BUILD_DIR [OUT_DIR] [extra --set ...]
set -e
build=${1:?usage: bench/elastic_spall.sh BUILD_DIR [OUT_DIR]}
out=${2:-out/elastic_spall}
shift 2 || shift $#
here=$(dirname "$0")
export OMP_WAIT_POLICY=passive
"$build/bin/bearingsim" run "$here/elastic_spall.toml" --out "$out/spall" --overwrite --quiet "$@"
sed '/^\[\[defects\]\]/,$d' "$here/elastic_spall.toml" > "$out/healthy.toml"
"$build/bin/bearingsim" run "$out/healthy.toml" --out "$out/healthy" --overwrite --quiet "$@"
for run in spall healthy; do
  /usr/bin/python3 - "$out/$run/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
d = s["diagnosis"]
print(sys.argv[1], "detected:", d["detected"], "resolution", round(d["resolution_hz"], 1), "Hz",
      "wall", round(s["timing"]["wall_s"]), "s")
for name, l in d["lines"].items():
    print("  ", name, l["status"], round(l.get("measured_hz", 0), 1), "Hz", round(l.get("snr_db", 0), 1), "dB")
PY
done
