#!/usr/bin/env bash
# The studies beside `ppc-drake report` whose results the README's generated tables read: the
# towing spread (every controller, the tuned PID), ppc-ff-bias's walk varied, the barrier
# filter's masses, the MPC's weights, the table's claims under other estimators, and the
# searches' worst cases flown again. Run from the
# repository's root after `ppc-drake report`, at the same code; then `ppc-drake report --readme`.
# `report/studies.sh towing walk` runs those parts only (cbf-mass reads the report's comparison,
# so it runs after the report; shortfall and stall read a search's worst case, so they run
# after report/falsify.sh; the others need not wait for either).
set -euo pipefail
cd "$(dirname "$0")/.."
sim() { echo "+ ppc-drake simulate $*" >&2; ppc-drake simulate "$@" >/dev/null; }
parts=" ${*:-towing cbf-mass walk fuel estimator shortfall stall} "
part() { [[ $parts == *" $1 "* ]]; }

if part towing; then
    sim towing --out report/towing
    sim towing --controller pid --config ppc_drake/scenario/tuned/towing-pid.yaml \
        --out report/towing-pid-tuned
    for controller in pid-cbf ppc-ff-cbf mpc; do
        sim towing --controller "$controller" --out "report/towing-$controller"
    done
fi

if part cbf-mass; then
    # The barrier filter's masses, on the comparison campaign's lightest paper-orbit draw (run 4,
    # 217 kg) and its heaviest (run 1, 293 kg): the filter holding for the campaign's range (the
    # preset's, 200-300 kg, at its rule's rate) and for 200 kg only (the campaign's lower bound)
    # at that rate; on the lightest, also 300 kg only (the PID's nominal mass) and 200 kg only at
    # 0.1 1/s, and the range at 0.1 1/s (below its least rate), so that the table tells the
    # masses from the rate.
    compare=report/campaign-paper-orbit-compare/runs
    for controller in pid-cbf ppc-ff-cbf; do
        for run in 4 1; do
            out=report/cbf-mass/$run-$controller
            sim paper-orbit --controller "$controller" --config "$compare/$run.yaml" \
                --out "$out-range"
            rate=$(python -c "import json, sys
print(repr(json.load(open(sys.argv[1]))['runs'][sys.argv[2]]['barrier']['rate_1_s']))" \
                "$out-range/metrics.json" "$controller")
            sim paper-orbit --controller "$controller" --config "$compare/$run.yaml" \
                --set "cbf.mass_range_kg=[200, 200]" --set "cbf.rate_1_s=$rate" --out "$out-200"
        done
        out=report/cbf-mass/4-$controller
        for mass in 300 200; do
            sim paper-orbit --controller "$controller" --config "$compare/4.yaml" \
                --set "cbf.mass_range_kg=[$mass, $mass]" --set cbf.rate_1_s=0.1 \
                --out "$out-$mass-slow"
        done
        sim paper-orbit --controller "$controller" --config "$compare/4.yaml" \
            --set cbf.rate_1_s=0.1 --out "$out-range-slow"
    done
fi

if part walk; then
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
fi

if part fuel; then
    # The MPC's weights on the 10 mN thrusters (docs/mpc-cbf.md), seed 0: its L1 fuel term off
    # (the preset) and at two weights a decade apart; its effort weight a decade either side of
    # the preset's 1e5; and ppc-ff-bias on the same run, to set them beside.
    for c in 0 0.03 0.3; do
        sim orbit-pwm --controller mpc --set "mpc.fuel_weight=$c" --out "report/fuel/orbit-pwm-$c"
    done
    for r in 1e4 1e6; do
        sim orbit-pwm --controller mpc --set "mpc.effort_weight=$r" \
            --out "report/fuel/orbit-pwm-effort-$r"
    done
    sim orbit-pwm --controller ppc-ff-bias --out report/fuel/orbit-pwm-ppc-ff-bias
fi

if part estimator; then
    # The air-bearing claims under other estimators (docs/model.md §7.2), seed 0, for the paper's
    # law, its ablations and the PID: the preset's Kalman filter fed the commanded force; the
    # same filter with the force as process noise, at the preset's process noise (1e-4 m/s^2)
    # and at ten times it (the fans' 0.5 N over 300 kg is 1.7e-3 m/s^2); fed the force, its
    # process noise a decade either side; and the true state, no camera.
    # A run that does not keep the corridor is a result here (exit 3), not the script's error.
    table() { sim air-bearing "$@" || [ $? -eq 3 ]; }
    for c in ppc ppc-only rbfnn-only pid; do
        out=report/estimator
        table --controller "$c" --out "$out/known-command-$c"
        table --controller "$c" --set camera.model_mass_kg=null --out "$out/process-noise-$c"
        table --controller "$c" --set camera.model_mass_kg=null \
            --set camera.acceleration_std_m_s2=1e-3 --out "$out/process-noise-10x-$c"
        table --controller "$c" --set camera.acceleration_std_m_s2=1e-5 \
            --out "$out/process-0.1x-$c"
        table --controller "$c" --set camera.acceleration_std_m_s2=1e-3 \
            --out "$out/process-10x-$c"
        table --controller "$c" --set camera=null --out "$out/true-state-$c"
    done
    # The true state again with the fans' lag cut to a twentieth (0.2 s to 0.01 s): does the
    # law's error with the true state come from the lag?
    table --controller ppc --set camera=null --set servo_fans.time_constant_s=0.01 \
        --out report/estimator/true-state-fast-fans-ppc
fi

if part shortfall; then
    # What breaks ppc-ff-bias in the air-bearing search's worst case: the case as found, then
    # with one group of its values put back at the preset's (the fans delivering what was
    # asked; no camera latency; no added forces), then with every fan side at one share of
    # what was asked; and ppc-ff, the same law without the bias estimate, on the case as found.
    worst=report/falsify/air-bearing-ppc-ff-bias/worst.yaml
    out=report/shortfall
    bias() { sim air-bearing --controller ppc-ff-bias --config "$worst" "$@"; }
    bias --out "$out/as-found"
    bias --set "perturbation.side_scale=[1, 1, 1, 1]" --set "perturbation.misalignment_rad=[0]" \
        --out "$out/fans-as-asked"
    bias --set camera.latency_s=0 --out "$out/no-latency"
    bias --set "perturbation.bias_n=[0, 0]" --set "perturbation.sine_amplitude_n=[0, 0]" \
        --set "perturbation.step_n=[0, 0]" --out "$out/no-added-forces"
    for share in 0.95 0.9 0.8; do
        bias --set "perturbation.side_scale=[$share, $share, $share, $share]" \
            --out "$out/every-side-$share"
    done
    sim air-bearing --controller ppc-ff --config "$worst" --out "$out/ppc-ff-as-found"
fi

if part stall; then
    # The paper's law stalls the preset's RK3 in the orbit-pwm search's worst case: flown again
    # on radau3 (L-stable), whether the run recovers, breaches or fails where RK3 stalled.
    sim orbit-pwm --controller ppc --config report/falsify/orbit-pwm-ppc/worst.yaml \
        --set simulator_config.integration_scheme=radau3 --out report/stall/orbit-pwm-ppc-radau3 \
        || [ $? -eq 3 ]  # a run that fails is this study's result (exit 3), not the script's error
fi
