#!/usr/bin/env bash
# The falsification study the README's falsification table reads: `ppc-drake falsify` for the
# paper's law and every compared controller, on each scenario with a default search file
# (ppc_drake/scenario/search/), each at its scenario's budget per method. Run from the
# repository's root at the same code as `ppc-drake report` (the table sets it beside the
# report's campaigns); then `ppc-drake report --readme`. A rerun at the same code resumes what
# is missing; a search folder made by other code is refused, not redone (its evaluations would
# mix two codes): after a change to the package, delete report/falsify/ first.
# `report/falsify.sh orbit-pwm` searches the named scenarios only; the README's table says which
# searches are missing.
set -euo pipefail
cd "$(dirname "$0")/.."
# Evaluations per method: an orbit-pwm run of 4000 s with its PWM takes about 30 s here (the
# MPC's about 50 s), a paper-orbit run about 2 s. On orbit-pwm the budget is smaller: 16 (two
# CMA-ES generations of 8) for the paper's law, 12 for the others, and 4 for the PID (every
# run of its Monte Carlo already breaches), so that the scenario's searches take about an hour
# on 2 cores.
declare -A budget=([paper-orbit]=40 [air-bearing]=24 [orbit-pwm]=12
    [orbit-pwm/ppc]=16 [orbit-pwm/pid]=4)
scenarios=("$@")
[ ${#scenarios[@]} -gt 0 ] || scenarios=(paper-orbit air-bearing orbit-pwm)
for scenario in "${scenarios[@]}"; do
    # The paper's law and the best of the comparison first, the slowest (mpc) last.
    for controller in ppc ppc-ff-bias ppc-ff ppc-ff-cbf pid-cbf pid mpc; do
        n=${budget[$scenario/$controller]:-${budget[$scenario]}}
        echo "+ ppc-drake falsify $scenario --controller $controller --budget $n" >&2
        ppc-drake falsify "$scenario" --controller "$controller" --budget "$n" \
            --out "report/falsify/$scenario-$controller" >/dev/null
    done
done
