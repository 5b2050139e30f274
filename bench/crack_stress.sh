#!/bin/sh
# The stress field of a crack under the passing balls (docs/studies.md): the cracked elastic
# 6208 of bench/crack_stress.toml and its twin without the crack, then
# bench/crack_stress.py draws the von Mises stress round the crack at four frames.
# Usage: bench/crack_stress.sh BUILD_DIR [OUT_DIR] [extra --set ...]
set -e
build=${1:?usage: bench/crack_stress.sh BUILD_DIR [OUT_DIR]}
out=${2:-out/crack_stress}
shift 2 || shift $#
here=$(dirname "$0")
export OMP_WAIT_POLICY=passive
mkdir -p "$out"
"$build/bin/bearingsim" run "$here/crack_stress.toml" --out "$out/crack" --overwrite --quiet "$@"
sed '/^\[\[defects\]\]/,$d' "$here/crack_stress.toml" > "$out/healthy.toml"
"$build/bin/bearingsim" run "$out/healthy.toml" --out "$out/healthy" --overwrite --quiet "$@"
/usr/bin/python3 "$here/crack_stress.py" "$out/crack" "$out/healthy" "$out/crack_stress.png"
