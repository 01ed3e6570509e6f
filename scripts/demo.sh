#!/usr/bin/env bash
# The README's main command: install what is missing, build, run the demo campaign (a real sweep of small
# steady inclines over N_c and theta, a few minutes on 2 cores), and show its results from the database.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
make -j2
db=${DB:-demo.db}
build/sweep run campaigns/demo.yaml --db "$db"
echo
echo "sqlite3 $db \"SELECT Nc, theta, v_s, h_c, phi_bulk, steady FROM job_results ORDER BY Nc, theta\""
sqlite3 -header -column "$db" "SELECT Nc, theta, v_s, h_c, phi_bulk, steady FROM job_results ORDER BY Nc, theta"
