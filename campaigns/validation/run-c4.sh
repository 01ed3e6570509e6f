#!/usr/bin/env bash
# Validation runs of docs/validation.md ("Validation runs"): ACCEPTANCE C4 (steady chute force balance) and D3
# (Bagnold profile) on a small chute, cohesionless and cohesive. Each run takes minutes of CPU.
#   bash campaigns/validation/run-c4.sh [OUTDIR]
set -eu
here=$(cd "$(dirname "$0")" && pwd); dem="$here/../../build/dem"; out=${1:-runs/validation}
mkdir -p "$out"
"$dem" incline --out "$out/c4_nc0" --Lx 8 --Ly 8 --H 12 --theta 24 --Nc 0 --t-collapse 2 --window 20 \
    --steady-tol 0.05 --t-avg 100 --t-max 500 --sample-every 0.05 &
"$dem" incline --out "$out/c4_nc100" --Lx 8 --Ly 8 --H 20 --theta 29 --Nc 100 --t-collapse 2 --window 20 \
    --steady-tol 0.05 --t-avg 100 --t-max 500 --sample-every 0.05 &
wait
for r in c4_nc0:24 c4_nc100:29; do
    d=${r%%:*}; th=${r##*:}
    echo "$d: $(grep -E '^(steady|arrested|v_s|h_c|phi_bulk|bagnold_r2|base_balance_x|base_balance_z):' "$out/$d/summary.yaml" | tr '\n' ' ')"
    bash "$here/c4check.sh" "$out/$d/result.h5" "$th"
done
