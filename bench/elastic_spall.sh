#!/bin/sh
# An outer-race spall in the elastic 6208 (docs/studies.md): its healthy twin (the same scene
# without the [[defects]] entry, diagnosed by the plain rule), then the spall run diagnosed
# against it (--baseline: the impact rule of docs/model.md §11.3).
# Usage: bench/elastic_spall.sh BUILD_DIR [OUT_DIR] [extra --set ...]
# (27 ms by default: 7 ball passes over the spall in the window; all seven in phase would
# give p = 4.9e-4, at the rule's edge of 5e-4; --set time.duration=0.04 gives 10.)
set -e
build=${1:?usage: bench/elastic_spall.sh BUILD_DIR [OUT_DIR]}
out=${2:-out/elastic_spall}
shift 2 || shift $#
here=$(dirname "$0")
export OMP_WAIT_POLICY=passive
mkdir -p "$out"
sed '/^\[\[defects\]\]/,$d' "$here/elastic_spall.toml" > "$out/healthy.toml"
"$build/bin/bearingsim" run "$out/healthy.toml" --out "$out/healthy" --overwrite --quiet "$@"
"$build/bin/bearingsim" run "$here/elastic_spall.toml" --out "$out/spall" --overwrite --quiet \
  --baseline "$out/healthy" "$@"
for run in spall healthy; do
  /usr/bin/python3 - "$out/$run/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
d = s["diagnosis"]
print(sys.argv[1], "detected:", d["detected"], "resolution", round(d["resolution_hz"], 1), "Hz",
      "wall", round(s["timing"]["wall_s"]), "s")
for name, l in d["lines"].items():
    i = l.get("impacts")
    timing = "" if not i else " impacts %d / %d, p %.1e / %.1e" % (
        i["signal"]["count"], i["envelope"]["count"], i["signal"]["p_value"],
        i["envelope"]["p_value"])
    print("  ", name, l["status"], round(l.get("measured_hz", 0), 1), "Hz",
          round(l.get("snr_db", 0), 1), "dB" + timing)
PY
done
