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
# Evaluations per method: an orbit-pwm run of 4000 s with its PWM takes about 40 s here (the
# MPC's several minutes), a paper-orbit run about 2 s. On orbit-pwm, 16 is two CMA-ES
# generations of 8: about 25 minutes per controller on 2 cores, the MPC's over an hour.
declare -A budget=([paper-orbit]=40 [air-bearing]=24 [orbit-pwm]=16)
scenarios=("$@")
[ ${#scenarios[@]} -gt 0 ] || scenarios=(paper-orbit air-bearing orbit-pwm)
for scenario in "${scenarios[@]}"; do
    # The paper's law and the best of the comparison first, the slowest (mpc) last.
    for controller in ppc ppc-ff-bias ppc-ff ppc-ff-cbf pid-cbf pid mpc; do
        echo "+ ppc-drake falsify $scenario --controller $controller" >&2
        ppc-drake falsify "$scenario" --controller "$controller" --budget "${budget[$scenario]}" \
            --out "report/falsify/$scenario-$controller" >/dev/null
    done
done
