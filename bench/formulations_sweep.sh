#!/bin/sh
# The fuel problems shot in psi_state and orbital_linear against the polar solver, through the CLI
# (thrust/formulation_shooting.hpp, docs/PROBLEM_FILES.md): one line per problem and formulation,
# status, cost minus polar's, boundary residual, H or K drift, the shot's wall time, the start
# whose extremal is reported, "sched" when the scheduled shooting gave it, "kept" when a later
# start's extremal was kept for spending less propellant. Run from anywhere after
# building build/primer: sh bench/formulations_sweep.sh
cd "$(dirname "$0")/.."
OUT="${TMPDIR:-/tmp}/formulations_sweep.json"
B=examples/thrust/circle_to_circle_fuel_orbital_linear.yaml
run() {
  label="$1"; shift
  for form in psi_state orbital_linear; do
    ./build/primer solve $B --json --set formulation=$form "$@" > "$OUT" 2>/dev/null
    python3 - "$label" "$form" "$OUT" <<'PY'
import json, sys
j = json.load(open(sys.argv[3]))
k = j.get('pmp_checks', {})
st = j.get('stages', [])
start = 'polar' if 'converged polar' in j.get('start', '') else ('impulsive' if j.get('start') else '-')
kept = 'kept' if any(s.startswith('kept this one') for s in st) else ''
sched = 'sched' if any('scheduled shooting' in s and j.get('start', '?') in s and 'iterations, max' in s for s in st) else ''
pc = j.get('polar_comparison', {})
drift = k.get('hamiltonian_drift', k.get('K_drift'))
print("%-28s %-14s %-13s diff %-10s res %-9s drift %-9s wall %-6s %s %s %s" % (sys.argv[1], sys.argv[2], j['status'],
   "%.1e" % pc['difference'] if 'difference' in pc and pc['difference'] is not None else '-',
   "%.1e" % k['boundary_residual'] if 'boundary_residual' in k else '-',
   "%.1e" % drift if drift is not None else '-',
   "%.2f" % j['summary']['wall_time'] if 'summary' in j else '-', start, sched, kept))
PY
  done
}
run "circles free"
run "circles T=4.5" --set duration=4.5
run "circles T=5.0" --set duration=5.0
run "circles angle=3.3" --set polar_angle=3.3
run "circles angle=3.6" --set polar_angle=3.6
run "circles T=5 angle=3.6" --set duration=5.0 --set polar_angle=3.6
run "ellipse target" --set 'target_orbit={apocenter: 1.8, pericenter: 1.4}'
run "ellipse target angle=3.2" --set 'target_orbit={apocenter: 1.8, pericenter: 1.4}' --set polar_angle=3.2
run "ellipse target T=5.8" --set 'target_orbit={apocenter: 1.8, pericenter: 1.4}' --set duration=5.8
run "ellipse dep (1.2,1)" --set 'initial_orbit={apocenter: 1.2, pericenter: 1}'
run "ellipse dep (q,k)" --set 'initial_orbit={energy: -0.4545454545454545, angular_momentum: 1.0444659357341871}'
run "ellipse dep T=4.8" --set 'initial_orbit={apocenter: 1.2, pericenter: 1}' --set duration=4.8
run "ellipse -> ellipse" --set 'initial_orbit={apocenter: 1.2, pericenter: 1}' --set 'target_orbit={apocenter: 1.8, pericenter: 1.4}'
run "fixed state" --set 'initial_state={r: 1, theta: 0.3, u_r: 0.05, u_theta: 1.02}' --set initial_orbit=null
run "fixed state T=4.5" --set 'initial_state={r: 1, theta: 0.3, u_r: 0.05, u_theta: 1.02}' --set initial_orbit=null --set duration=4.5
run "fixed state angle=3.0" --set 'initial_state={r: 1, theta: 0.3, u_r: 0.05, u_theta: 1.02}' --set initial_orbit=null --set polar_angle=3.0
run "circular fixed state" --set 'initial_state={r: 1, theta: 0.5, u_r: 0, u_theta: 1}' --set initial_orbit=null
run "a=0.5" --set a=0.5
run "a=1" --set a=1
run "a=2" --set a=2
run "a=5" --set a=5
run "a=10" --set a=10
run "a=1 T=5.0" --set a=1 --set duration=5.0
run "c=0.3 a=0.1 -> 3" --set c=0.3 --set 'target_orbit={apocenter: 3, pericenter: 3}'
