#!/usr/bin/env bash
# Stability evidence for the shipped NARC gains (docs/control-design.md):
# scales one gain at a time on condition 2 with sensor noise, switches the
# valve lag and the pressure filter off, and runs the robustness probes.
# Usage: scripts/gain-sweep.sh [path/to/ehs-sim]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
sim="${1:-$root/build/sim/ehs-sim}"
out="$(mktemp)"
trap 'rm -f "$out"' EXIT
case_() {  # label, law, scenario, override
  printf '%-28s ' "$1"
  "$sim" run --scenario "$3" --controller "$2" --noise --override "$4" --out "$out" |
    sed -E 's/^[^:]*: //'
}
c2=condition2_sudden_load.pbtxt
echo "== NARC, condition 2, standard sensor noise: one gain scaled at a time"
case_ "shipped" narc $c2 ""
for f in 0.25 0.5 2 4; do
  case_ "eta3 x $f" narc $c2 "controller { narc { eta3: $(awk "BEGIN{print 2.3e-3*$f}") } }"
done
for k in 150 600; do case_ "k1 = $k" narc $c2 "controller { narc { k1: $k } }"; done
for e in 100 1000; do case_ "eta2 = $e" narc $c2 "controller { narc { eta2: $e } }"; done
case_ "eps_h1 / 1000" narc $c2 "controller { narc { eps_h1: 0.1156 } }"
echo "== the shipped gains need the valve lag and the 10 Hz pressure filter"
# Without the lag the plant needs 62.5 us sub-steps (docs/plant-model.md).
case_ "valve lag off" narc $c2 "plant { valve { enabled: false } integration_substep_s: 62.5e-6 }"
case_ "pressure filter off" narc $c2 "filter { pressure_filter_enabled: false }"
echo "== robustness probes (the plant differs from the controller's model)"
for p in probes/valve_gain_minus30.pbtxt probes/supply_8mpa.pbtxt; do
  for law in drc narc; do case_ "$(basename $p .pbtxt) $law" $law $p ""; done
done
case_ "mass +25 % drc" drc $c2 "plant { load_mass_kg: 25 }"
case_ "mass +25 % narc" narc $c2 "plant { load_mass_kg: 25 }"
# Repeated fields append on merge: +5 kN then -10 kN at the same instant = -5 kN.
case_ "load -5 kN drc" drc $c2 "load { step { time_s: 10 force_n: -10000 } }"
case_ "load -5 kN narc" narc $c2 "load { step { time_s: 10 force_n: -10000 } }"
