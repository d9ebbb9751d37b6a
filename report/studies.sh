#!/usr/bin/env bash
# The studies beside `ppc-drake report` whose results the README's generated tables read: the
# towing spread (every controller, the tuned PID) and ppc-ff-bias's walk varied. Run from the
# repository's root after `ppc-drake report`, at the same code; then `ppc-drake report --readme`.
set -euo pipefail
cd "$(dirname "$0")/.."
sim() { echo "+ ppc-drake simulate $*" >&2; ppc-drake simulate "$@" >/dev/null; }

sim towing --out report/towing
sim towing --controller pid --config ppc_drake/scenario/tuned/towing-pid.yaml \
    --out report/towing-pid-tuned
for controller in mpc pid-cbf ppc-ff-cbf; do
    sim towing --controller "$controller" --out "report/towing-$controller"
done

# ppc-ff-bias's walk at a tenth and ten times each preset's rule (the rule's own is 1x).
sim towing --controller ppc-ff-bias --set bias_estimate.walk_m_s2_per_sqrt_s=3.3e-6 \
    --out report/walk/towing-0.1x
sim towing --controller ppc-ff-bias --set bias_estimate.walk_m_s2_per_sqrt_s=3.3e-4 \
    --out report/walk/towing-10x
tuned=ppc_drake/scenario/tuned/air-bearing-ppc-ff-bias.yaml
sim air-bearing --controller ppc-ff-bias --config "$tuned" \
    --set bias_estimate.walk_m_s2_per_sqrt_s=3e-7 --out report/walk/air-bearing-0.1x
sim air-bearing --controller ppc-ff-bias --config "$tuned" --out report/walk/air-bearing-1x
sim air-bearing --controller ppc-ff-bias --config "$tuned" \
    --set bias_estimate.walk_m_s2_per_sqrt_s=3e-5 --out report/walk/air-bearing-10x
