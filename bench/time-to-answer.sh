#!/usr/bin/env bash
# Time to an answer (issue 19 item 6): the copper Taylor bar at 190 m/s (Johnson-Cook 1983,
# frictionless anvil) run by strike at a sequence of spacings, (r, z) and the 3D quarter model,
# on $THREADS threads (default 1), each under /usr/bin/time. Prints one row per run: geometry,
# dx, particles, steps, wall s, user CPU s, Lf/L0 (summary.json's final_length / 25.4 mm) and
# Dm/D0 (largest_diameter / 7.62 mm, where the scenario measures it).
# Not run by CI.
#
#   bash bench/time-to-answer.sh                      # the default spacings
#   RZ="0.381e-3 0.254e-3" D3="" bash bench/time-to-answer.sh   # (r, z) only
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
strike="${STRIKE:-$root/target/release/strike}"
out="${OUT:-/tmp/strike-tta}"
threads="${THREADS:-1}"
rz="${RZ-0.381e-3 0.254e-3 0.1905e-3 0.127e-3}"
d3="${D3-0.381e-3 0.3175e-3 0.254e-3}"
mkdir -p "$out"
row() {
    local geo=$1 toml=$2 dx=$3 dir="$out/$1-$3"
    rm -rf "$dir"
    mkdir -p "$dir"
    # the bar's spacing, no pictures (they are output work, not the answer)
    sed -e "s/^spacing = .*/spacing = $dx/" "$toml" |
        awk '/^\[\[output.picture\]\]/{skip=1; next} /^\[/{skip=0} !skip' >"$dir/bar.toml"
    /usr/bin/time -f "%e %U" -o "$dir/time" "$strike" run --threads "$threads" --quiet \
        --out "$dir/o" "$dir/bar.toml" >/dev/null
    python3 - "$geo" "$dx" "$dir" <<'PY'
import json, sys, glob
geo, dx, d = sys.argv[1:]
s = json.load(open(glob.glob(d + "/o/**/summary.json", recursive=True)[0]))
wall, user = open(d + "/time").read().split()
m = s["measurements"]
print(f"{geo} dx {float(dx)*1e3:.4f} mm particles {s['particles']} steps {s['steps']} "
      f"wall {wall} s user {user} s Lf/L0 {m['final_length'] / 25.4e-3:.4f} "
      f"Dm/D0 {m.get('largest_diameter', float('nan')) / 7.62e-3:.3f}")
PY
}
for dx in $rz; do row rz "$root/examples/taylor-copper-rz.toml" "$dx"; done
for dx in $d3; do row 3d "$root/validation/taylor-copper-3d.toml" "$dx"; done
