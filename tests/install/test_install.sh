#!/usr/bin/env bash
# cmake --install into a scratch prefix, then: the installed CLI runs from another folder
# with its own data and prints its version; a consumer project finds the package with
# find_package(bearingsim CONFIG REQUIRED) and links bearingsim::coupling; the installed
# Python package (when built) imports from the prefix and runs a scene with the prefix's data.
# Usage: test_install.sh BUILD_DIR SOURCE_DIR [PYTHON_DIR relative to the prefix]
set -euo pipefail
build=$1 src=$2 python_dir=${3:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
cd "$work"   # nowhere near the source tree
env -u BEARINGSIM_DATA "$work/prefix/bin/bearingsim" --version | grep -E '^bearingsim [0-9.]+ \(git [0-9a-f]+'
test -f "$work/prefix/share/bearingsim/data/bearings/6208.toml"
test -f "$work/prefix/share/bearingsim/report/bearingsim_report.py"
test -f "$work/prefix/lib/cmake/bearingsim/bearingsimConfig.cmake"
# The man page (help2man, installed by scripts/install-deps.sh): this version, every subcommand
# that --help lists.
man="$work/prefix/share/man/man1/bearingsim.1"
if command -v help2man > /dev/null; then
  version=$(env -u BEARINGSIM_DATA "$work/prefix/bin/bearingsim" --version | awk '{print $2; exit}')
  grep -q "^\.TH BEARINGSIM \"1\" .* \"bearingsim $version\"" "$man"
  subcommands=$(env -u BEARINGSIM_DATA "$work/prefix/bin/bearingsim" --help |
                sed -n '/^Subcommands:/,$p' | awk 'NR > 1 && NF {print $1}')
  test -n "$subcommands"
  for sub in $subcommands; do
    grep -qx "$sub" "$man" || { echo "the man page lacks the subcommand $sub"; exit 1; }
  done
fi
# The installed program reads the installed catalogue: a scene naming catalogue entries.
env -u BEARINGSIM_DATA "$work/prefix/bin/bearingsim" scene "$work/prefix/share/bearingsim/data/scenes/6208_rigid_static.toml" > scene.toml
grep -q "^name = .6208" scene.toml
env -u BEARINGSIM_DATA "$work/prefix/bin/bearingsim" run "$work/prefix/share/bearingsim/data/scenes/6208_rigid_static.toml" \
    --quiet --out run --set time.duration=0.0005 --set rings.particles=4000
test -s run/summary.json
# The installed report reads the folder through the installed package's reader.
env -u BEARINGSIM_DATA "$work/prefix/bin/bearingsim" report run --quiet
test -s run/report.html
if [ -n "$python_dir" ]; then
  env -u BEARINGSIM_DATA PYTHONPATH="$work/prefix/$python_dir" PYTHONDONTWRITEBYTECODE=1 \
      /usr/bin/python3 - "$work/prefix" <<'PY'
import os, sys
from pathlib import Path
import bearingsim
prefix = Path(sys.argv[1]).resolve()
assert Path(bearingsim.__file__).resolve().is_relative_to(prefix), bearingsim.__file__
r = bearingsim.run(prefix / "share/bearingsim/data/scenes/6208_rigid_static.toml", out="pyrun",
                   set={"time.duration": 0.0005, "rings.particles": 4000})
assert Path(os.environ["BEARINGSIM_DATA"]).resolve() == prefix / "share/bearingsim/data"
assert r.status == "complete" and r.scene["bearing"]["name"] == "6208"
step, t, xy = r.frames("balls/position")
assert xy.shape[1:] == (9, 2)
print("python package:", bearingsim.version())
PY
  cmp <(/usr/bin/python3 -c 'import json,sys; d=json.load(open("run/summary.json")); print(d["load_distribution"])') \
      <(/usr/bin/python3 -c 'import json,sys; d=json.load(open("pyrun/summary.json")); print(d["load_distribution"])')
fi
cmake -S "$src/tests/install/consumer" -B consumer -DCMAKE_PREFIX_PATH="$work/prefix" > consumer.log
cmake --build consumer >> consumer.log
./consumer/consumer | tee out.txt
# Independent numbers: the divider 1 V·1/(3+1) and Harris's N = 3/2 discrete theory for nine
# balls without clearance, Qmax = Fr/Σcos^(5/2)ψ over the loaded balls = 0.4873·Fr.
grep -q '^Vmid 0.250000$' out.txt
awk '/^Qmax/ { exit !($2 > 2915 && $2 < 2933) }' out.txt
echo "install: ok"
