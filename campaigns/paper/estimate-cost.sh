#!/usr/bin/env bash
# estimate-cost.sh: job counts and estimated core-hours of the paper campaigns (README.md's table), from the
# jobs each file expands to. Runs no simulation: every file is added (`sweep add`, which validates against
# `dem SCENE --describe` and inserts, launching nothing) to a scratch database, and the cost of each job is
# computed from its parameters read back from `jobs`. The files of a set are also added to one database, so
# that a job shared by several campaigns (same parameters) is counted once in the set's total.
#   campaigns/paper/estimate-cost.sh [BUILD_DIR] [FILE...]     (default: build, every campaigns/paper/*.yaml)
# Cost model (see README.md for the assumptions):
#   grains  N = 0.6 Lx Ly H / v_mean + 2 Lx Ly, v_mean = pi/6 (1 + p^2) the mean grain volume (flow.h), the
#           second term the rough base;
#   step    dt = t_c/dt-factor, t_c of the lightest pair, m_eff = m_min/2 with m_min = (1-p)^3/(1+p^2) (the mean
#           grain mass is 1): hooke_* t_c = pi/sqrt(k_n/m_eff - gamma_n^2/4), gamma_n = sqrt(k_n)/Q;
#           hertz_dmt t_c = 3.2145 (m_eff/k_n)^2/5 (impact speed (g d)^1/2) (solver/contact.c, sim.c);
#   time    simulated time at the t-max bound, and at the earliest end: incline t-collapse + 3 windows + t-avg
#           (the first steady verdict), ramp (theta_pred - theta)/dtheta holds of t-step (t-step/10 below
#           theta-fast) with theta_pred from
#           the paper's static locus tau = 0.07 N_c + mu sigma (mu 0.38 at N_c = 0, else 0.48; M/A = 0.6 H/v_mean),
#           pile 55 + t-avg (55: the settling time of the N_c = 0 test pile, docs/validation.md);
#   speed   2.5e7 particle-steps per second per core at N_c = 0, 1.6e7 for cohesive runs (docs/performance.md).
# Output: one markdown row per file, then the totals of each set (reduced, full): files summed, and distinct.
# Units: length d, time (d/g)^1/2; cost in core-hours, longest job in hours on one core.
set -u
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
B=${1:-build}
[ $# -gt 0 ] && shift
B=$(cd "$B" && pwd) || exit 2
[ -x "$B/sweep" ] && [ -x "$B/dem" ] || { echo "estimate-cost.sh: no sweep or dem in $B" >&2; exit 2; }
if [ $# -gt 0 ]; then FILES=("$@"); else FILES=("$ROOT"/campaigns/paper/*.yaml); fi
TMP=$(mktemp -d /tmp/paper-cost-XXXXXX)
trap 'rm -rf "$TMP"' EXIT

# jobs_of DB: one line per job: scene model Nc kn Q p Lx Ly H dt_factor t_max t_collapse window t_avg theta
# dtheta t_step theta_fast (absent values as 0)
jobs_of() {
    "$B/sweep" query --db "$1" "SELECT scene, model, Nc, kn, Q, polydispersity, Lx, Ly, H, dt_factor, t_max,
        coalesce(json_extract(params, '\$.params.\"t-collapse\"'), 0), coalesce(json_extract(params, '\$.params.window'), 0),
        coalesce(json_extract(params, '\$.params.\"t-avg\"'), 0), coalesce(theta, 0),
        coalesce(json_extract(params, '\$.params.dtheta'), 0), coalesce(json_extract(params, '\$.params.\"t-step\"'), 0),
        coalesce(json_extract(params, '\$.params.\"theta-fast\"'), 0)
        FROM jobs ORDER BY id" | tr '|' ' '
}

# cost: reads jobs_of lines; prints "jobs core_h_low core_h_high longest_h"
cost() {
    awk 'function asin(x) { return atan2(x, sqrt(1 - x * x)) }
    {
        scene = $1; model = $2; Nc = $3; kn = $4; Q = $5; p = $6; Lx = $7; Ly = $8; H = $9; nf = $10; tmax = $11
        tcol = $12; win = $13; tavg = $14; th = $15; dth = $16; tstep = $17; thf = $18
        pi = atan2(0, -1); vmean = pi / 6 * (1 + p * p)
        N = 0.6 * Lx * Ly * H / vmean + 2 * Lx * Ly
        meff = (1 - p) ^ 3 / (1 + p * p) / 2
        if (model == "hertz_dmt") tc = 3.2145 * (meff / kn) ^ 0.4
        else { g = sqrt(kn) / Q; tc = pi / sqrt(kn / meff - g * g / 4) }
        dt = tc / nf
        if (scene == "incline") tlo = tcol + 3 * win + tavg
        else if (scene == "pile") tlo = 55 + tavg
        else { # ramp: hold time up to the paper-locus start angle
            mu = Nc > 0 ? 0.48 : 0.38; s = 0.6 * H / vmean; x = 0.07 * Nc / (s * sqrt(1 + mu * mu))
            tp = x < 1 ? (asin(x) + atan2(mu, 1)) * 180 / pi : 90
            tf = thf > th ? (tp < thf ? tp : thf) : th  # the quick climb (holds of t-step/10) ends here
            tlo = ((tf - th) / dth) * tstep / 10 + (tp > tf ? (tp - tf) / dth : 0) * tstep
        }
        if (tlo > tmax) tlo = tmax
        rate = Nc > 0 ? 1.6e7 : 2.5e7
        lo = N * tlo / dt / rate / 3600; hi = N * tmax / dt / rate / 3600
        n++; slo += lo; shi += hi; if (hi > mx) mx = hi
    }
    END { printf "%d %.1f %.1f %.1f\n", n, slo, shi, mx }'
}

declare -A sum_n=([reduced]=0 [full]=0)
echo "| file | jobs | core-h, earliest end | core-h, t-max bound | longest job, h (t-max bound) |"
echo "| --- | ---: | ---: | ---: | ---: |"
for f in "${FILES[@]}"; do
    name=$(basename "$f" .yaml)
    case "$name" in *-full) set=full ;; *) set=reduced ;; esac
    set_db="$TMP/$set.db"
    if ! "$B/sweep" add "$f" --db "$TMP/$name.db" --dem "$B/dem" -q >/dev/null 2>"$TMP/err" ||
        ! "$B/sweep" add "$f" --db "$set_db" --dem "$B/dem" -q >/dev/null 2>>"$TMP/err"; then
        echo "estimate-cost.sh: $f:" >&2; cat "$TMP/err" >&2; exit 1
    fi
    read -r n lo hi mx < <(jobs_of "$TMP/$name.db" | cost)
    sum_n[$set]=$((sum_n[$set] + n))
    echo "| $name.yaml | $n | $lo | $hi | $mx |"
done
for s in reduced full; do
    [ -f "$TMP/$s.db" ] || continue
    read -r n lo hi mx < <(jobs_of "$TMP/$s.db" | cost)
    echo "| **$s set, distinct jobs** (files sum to ${sum_n[$s]}) | $n | $lo | $hi | $mx |"
done
