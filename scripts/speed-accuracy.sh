#!/usr/bin/env bash
# speed-accuracy.sh: the tables and plots of the speed-against-error study (issue 8; docs/speed-accuracy.md,
# sections 5 and 6) from the database of campaigns/speed-accuracy/{flow,plug,softer-2e7}.yaml.
#
#   scripts/speed-accuracy.sh [--build DIR] [--db DB] [--export] [--out DIR]
#
# 1. Copies DB (default: restores docs/speed-accuracy/sa.sql.gz) into DIR/speed-accuracy/sa.db (default DIR:
#    build). With --db, the copy is made with sqlite3 .backup (consistent while a sweep writes), and the time
#    series of the long-reference and base-seed runs are read from their result.h5 (h5dump) into the table
#    sa_series(job_id, t, ke, bx, bz, u); --export then writes docs/speed-accuracy/sa.sql.gz (the raw tables
#    and sa_series) so that the study can be rebuilt without the run folders.
# 2. Derived tables, all rebuilt here (SQL below): sa_base (each campaign's base case), sa_runs (one row per
#    finished job, with the one choice it changes and its cost), sa_scatter (mean and standard deviation over
#    the base seeds), sa_pareto (each choice against the base: error, whether it exceeds the seed scatter,
#    cost ratio), sa_window (the steady-state window / tolerance and averaging time, after the fact on the
#    long reference's time series).
# 3. Renders OUT/study.md from docs/speed-accuracy/study.md.in (`sweep render`) and draws OUT/pareto.png
#    (gnuplot); OUT is docs/speed-accuracy unless --out names another folder (tests/orch/test_speed_accuracy.sh
#    rebuilds into a scratch one and compares study.md with the committed file byte for byte).
# Units: length d, time (d/g)^1/2, velocity (g d)^1/2, stress m g/d^2; cost in particle-steps and CPU seconds.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build" db="" export=0 outdir=""
while [ $# -gt 0 ]; do
    case "$1" in
    --build) build="$2"; shift 2 ;;
    --db) db="$2"; shift 2 ;;
    --export) export=1; shift ;;
    --out) outdir="$2"; shift 2 ;;
    *) echo "speed-accuracy.sh: unknown argument '$1' (see the header of $0)" >&2; exit 2 ;;
    esac
done
for c in sqlite3 gnuplot; do
    command -v $c >/dev/null || { echo "speed-accuracy.sh: $c is needed (scripts/install-deps.sh)" >&2; exit 2; }
done
doc="$root/docs/speed-accuracy"
dump="$doc/sa.sql.gz"
outdir="${outdir:-$doc}"
mkdir -p "$outdir"
work="$build/speed-accuracy" # the database copy and scratch files (OUT/work with --out)
[ "$outdir" != "$doc" ] && work="$outdir/work"
mkdir -p "$work"
out="$work/sa.db"
rm -f "$out" "$out.tmp"

raw_tables="meta campaigns campaign_revisions campaign_jobs param_columns jobs attempts results result_scalars"

if [ -n "$db" ]; then
    [ -f "$db" ] || { echo "speed-accuracy.sh: no database '$db'" >&2; exit 2; }
    sqlite3 "$db" ".backup '$out.tmp'"
    dbdir=$(cd "$(dirname "$db")" && pwd) # run folders are relative to the database's
    # the time series of the long references (steady-tol < 0.01), for the window study
    sqlite3 "$out.tmp" "DROP TABLE IF EXISTS sa_series;
        CREATE TABLE sa_series (job_id INTEGER, t REAL, ke REAL, bx REAL, bz REAL, u REAL);"
    sqlite3 -separator ' ' "$out.tmp" "SELECT j.id, j.run_dir FROM jobs j WHERE j.state = 'done' AND j.scene = 'incline'
        AND j.steady_tol < 0.01" |
    while read -r id dir; do
        case "$dir" in /*) ;; *) dir="$dbdir/$dir" ;; esac
        h5="$dir/result.h5"
        [ -f "$h5" ] || { echo "speed-accuracy.sh: job $id: no $h5 (series skipped)" >&2; continue; }
        for d in t ke_per_grain base_balance_x base_balance_z mean_vx; do
            h5dump -m %.10g -y -w 0 -d "/timeseries/$d" -o "$work/$d.txt" "$h5" >/dev/null
            tr ',' '\n' < "$work/$d.txt" | awk 'NF { print $1 }' > "$work/$d.col"
        done
        paste -d, "$work/t.col" "$work/ke_per_grain.col" "$work/base_balance_x.col" "$work/base_balance_z.col" \
            "$work/mean_vx.col" | awk -F, -v id="$id" '{ print id "," $0 }' > "$work/series.csv"
        sqlite3 "$out.tmp" ".mode csv" ".import '$work/series.csv' sa_series"
    done
    if [ "$export" = 1 ]; then
        mkdir -p "$doc"
        { echo "PRAGMA application_id = $(sqlite3 "$out.tmp" 'PRAGMA application_id');"
          echo "PRAGMA user_version = $(sqlite3 "$out.tmp" 'PRAGMA user_version');"
          echo "BEGIN;" # one transaction: restoring row by row would sync the disk at every row
          sqlite3 "$out.tmp" .schema
          for t in $raw_tables sa_series; do sqlite3 "$out.tmp" ".mode insert $t" "SELECT * FROM $t"; done
          echo "COMMIT;"
        } | gzip -9n > "$dump.tmp"
        mv "$dump.tmp" "$dump"
        echo "speed-accuracy.sh: wrote $dump ($(stat -c %s "$dump") bytes)"
    fi
else
    [ -f "$dump" ] || { echo "speed-accuracy.sh: no $dump (run with --db DB first)" >&2; exit 2; }
    gzip -dc "$dump" | sqlite3 "$out.tmp"
fi

sqlite3 "$out.tmp" <<'SQL'
DROP TABLE IF EXISTS sa_base; DROP TABLE IF EXISTS sa_runs; DROP TABLE IF EXISTS sa_scatter;
DROP TABLE IF EXISTS sa_pareto; DROP TABLE IF EXISTS sa_window;
-- The base case of each campaign (its files' headers): every other row changes one of these.
CREATE TABLE sa_base (campaign TEXT PRIMARY KEY, Nc REAL, kn REAL, L REAL, H REAL);
INSERT INTO sa_base VALUES ('sa-flow', 0, 2e5, 8, 12), ('sa-plug', 92.83, 2e5, 8, 16),
                           ('sa-softer-2e7', 43.09, 2e5, 5, 12);
-- One row per finished job. choice: what it changes from the base ('seed' rows are the base itself).
-- mps: particle-steps in millions (mobile grains x steps), the machine-independent cost; cpu_s: the CPU time of
-- all the job's attempts (user + system, one thread), wall_s: the wall time of the last.
CREATE TABLE sa_runs AS
SELECT r.campaign, r.job_id, r.seed, r.Nc, r.kn,
       CASE WHEN j.steady_tol < 0.01 THEN 'tol'
            WHEN r.kn <> b.kn THEN 'stiff'
            WHEN j.dt_factor <> 50 THEN 'dt'
            WHEN j.Lx <> b.L THEN 'L'
            WHEN r.H <> b.H THEN 'H'
            WHEN j.base_thickness <> 1.8 THEN 'base'
            WHEN j.skin <> 0.1 THEN 'skin'
            ELSE 'seed' END AS choice,
       CASE WHEN j.steady_tol < 0.01 THEN 'long reference (never steady, to t-max)'
            WHEN r.kn <> b.kn THEN printf('stiff (N_c %g, k_n %.0e), seed %d', r.Nc, r.kn, r.seed)
            WHEN j.dt_factor <> 50 THEN printf('dt = t_c/%g', j.dt_factor)
            WHEN j.Lx <> b.L THEN printf('L_x = L_y = %g', j.Lx)
            WHEN r.H <> b.H THEN printf('H = %g', r.H)
            WHEN j.base_thickness <> 1.8 THEN printf('base %g d', j.base_thickness)
            WHEN j.skin <> 0.1 THEN printf('skin %g d', j.skin)
            ELSE printf('base, seed %d', r.seed) END AS label,
       j.dt_factor, j.Lx AS L, r.H, j.base_thickness, j.skin,
       r.v_s, r.h_c, r.phi_bulk AS phi, r.yield_tau AS tau_y, r.steady, r.arrested, r.sim_time,
       r.n_grains, r.steps, r.n_grains * r.steps / 1e6 AS mps,
       (SELECT sum(a.user_s + a.sys_s) FROM attempts a WHERE a.job_id = r.job_id) AS cpu_s, r.wall_s
FROM job_results r JOIN jobs j ON j.id = r.job_id JOIN sa_base b ON b.campaign = r.campaign;
-- Seed scatter of the base: mean and sample standard deviation over its seeds.
CREATE TABLE sa_scatter AS
SELECT campaign, count(*) AS n,
       avg(v_s) AS v_s, sqrt(max(0, (sum(v_s * v_s) - count(*) * avg(v_s) * avg(v_s)) / (count(*) - 1))) AS sd_v_s,
       avg(h_c) AS h_c, sqrt(max(0, (sum(h_c * h_c) - count(*) * avg(h_c) * avg(h_c)) / (count(*) - 1))) AS sd_h_c,
       avg(phi) AS phi, sqrt(max(0, (sum(phi * phi) - count(*) * avg(phi) * avg(phi)) / (count(*) - 1))) AS sd_phi,
       avg(tau_y) AS tau_y,
       sqrt(max(0, (sum(tau_y * tau_y) - count(*) * avg(tau_y) * avg(tau_y)) / (count(*) - 1))) AS sd_tau_y,
       avg(mps) AS mps, avg(cpu_s) AS cpu_s
FROM sa_runs WHERE choice = 'seed' GROUP BY campaign HAVING count(*) >= 2;
-- Each run against the base mean. A difference "exceeds the scatter" when it is larger than
-- 2 s sqrt(1 + 1/n): twice the standard deviation of (one run - the mean of n seeds), s the seed sd.
CREATE TABLE sa_pareto AS
SELECT r.campaign, r.job_id, r.choice, r.label, r.seed,
       100.0 * (r.v_s - s.v_s) / s.v_s AS dv_pct, r.h_c - s.h_c AS dh_c, r.phi - s.phi AS dphi,
       r.tau_y - s.tau_y AS dtau_y,
       abs(r.v_s - s.v_s) > 2 * s.sd_v_s * sqrt(1 + 1.0 / s.n) AS v_beyond,
       abs(r.h_c - s.h_c) > 2 * s.sd_h_c * sqrt(1 + 1.0 / s.n) AS h_beyond,
       abs(r.phi - s.phi) > 2 * s.sd_phi * sqrt(1 + 1.0 / s.n) AS phi_beyond,
       r.mps / s.mps AS cost_ratio, r.mps, r.cpu_s
FROM sa_runs r JOIN sa_scatter s ON s.campaign = r.campaign;
CREATE TABLE sa_window (campaign TEXT, job_id INTEGER, window REAL, tol REAL, t_steady REAL, u_avg REAL,
                        u_ref REAL, bias_pct REAL, cost_t REAL, t_avg REAL, block_sd_pct REAL, n_blocks INTEGER);
SQL

# The window study, after the fact on each long reference's time series (samples every 0.1):
# - the steady test of dem (solver/scene_flow.c: three consecutive windows of mean KE per grain within a
#   relative spread tol, and the last window's base balances b_x, b_z within tol of 1), replayed for
#   windows of 25, 50, 100 and tol 0.02, 0.05, 0.1 from the end of the collapse stage: t_steady, then the
#   bias of the mean of u (the mass-averaged downslope velocity) over the next 200 against u_ref, the mean
#   over the second half of the run; cost_t = t_steady + 200, the simulated time to a result;
# - the statistical error of a t_avg-long average: the standard deviation of the means of consecutive
#   t_avg blocks of u over the second half of the run, in % of u_ref (rows with window = 0).
sqlite3 -separator ' ' "$out.tmp" "SELECT r.campaign, r.job_id, j.t_collapse FROM sa_runs r JOIN jobs j ON j.id = r.job_id
    WHERE r.choice = 'tol'" | while read -r camp id tcol; do
    sqlite3 -separator ' ' "$out.tmp" "SELECT t, ke, bx, bz, u FROM sa_series WHERE job_id = $id ORDER BY t" > "$work/ref.txt"
    [ -s "$work/ref.txt" ] || continue
    awk -v camp="$camp" -v id="$id" -v tcol="$tcol" '
    { t[NR] = $1; ke[NR] = $2; bx[NR] = $3; bz[NR] = $4; u[NR] = $5; n = NR }
    END {
        dts = t[2] - t[1]; tend = t[n]; half = tend / 2; su = 0; nu = 0
        for (i = 1; i <= n; i++) if (t[i] > half) { su += u[i]; nu++ }
        uref = su / nu
        split("25 50 100", W, " "); split("0.02 0.05 0.1", T, " ")
        for (a = 1; a <= 3; a++) for (b = 1; b <= 3; b++) {
            w = W[a]; tol = T[b]; nw = 0; ts = -1
            for (s = tcol; s + w <= tend + 1e-9 && ts < 0; s += w) {
                k = 0; sk = sx = sz = 0
                for (i = 1; i <= n; i++) if (t[i] > s && t[i] <= s + w + 1e-9) { sk += ke[i]; sx += bx[i]; sz += bz[i]; k++ }
                if (k == 0) break
                nw++; wk[nw] = sk / k; lx = sx / k; lz = sz / k
                if (nw >= 3) {
                    lo = hi = wk[nw]; m = 0
                    for (q = nw - 2; q <= nw; q++) { if (wk[q] < lo) lo = wk[q]; if (wk[q] > hi) hi = wk[q]; m += wk[q] / 3 }
                    if ((hi - lo) / m <= tol && (lx - 1 < tol && 1 - lx < tol) && (lz - 1 < tol && 1 - lz < tol)) ts = s + w
                }
            }
            if (ts < 0 || ts + 200 > tend + 1e-9) { printf "%s,%s,%g,%g,,,%.10g,,,200,,\n", camp, id, w, tol, uref; continue }
            sa = 0; na = 0
            for (i = 1; i <= n; i++) if (t[i] > ts && t[i] <= ts + 200 + 1e-9) { sa += u[i]; na++ }
            ua = sa / na
            printf "%s,%s,%g,%g,%.10g,%.10g,%.10g,%.10g,%.10g,200,,\n", camp, id, w, tol, ts, ua, uref, 100 * (ua - uref) / uref, ts + 200
        }
        split("25 50 100 200", A, " ")
        for (a = 1; a <= 4; a++) {
            L = A[a]; nb = 0; sb = sb2 = 0
            for (s = half; s + L <= tend + 1e-9; s += L) {
                k = 0; m = 0
                for (i = 1; i <= n; i++) if (t[i] > s && t[i] <= s + L + 1e-9) { m += u[i]; k++ }
                if (k == 0) continue
                m /= k; nb++; sb += m; sb2 += m * m
            }
            if (nb >= 2) { mb = sb / nb; sd = sqrt((sb2 - nb * mb * mb) / (nb - 1) > 0 ? (sb2 - nb * mb * mb) / (nb - 1) : 0)
                printf "%s,%s,0,,,,%.10g,,,%g,%.10g,%d\n", camp, id, uref, L, 100 * sd / uref, nb }
        }
    }' "$work/ref.txt" > "$work/window.csv"
    sqlite3 "$out.tmp" ".mode csv" ".import '$work/window.csv' sa_window"
done
# empty CSV fields are imported as '' : make them NULL
sqlite3 "$out.tmp" "UPDATE sa_window SET t_steady = NULLIF(t_steady, ''), u_avg = NULLIF(u_avg, ''),
    bias_pct = NULLIF(bias_pct, ''), cost_t = NULLIF(cost_t, ''), block_sd_pct = NULLIF(block_sd_pct, ''),
    n_blocks = NULLIF(n_blocks, ''), tol = NULLIF(tol, '');"
mv "$out.tmp" "$out"

# Pareto plot: |error of v^s| (% of the base mean) against the cost (particle-steps), one panel per case:
# the numerical choices (dt, box, base, skin) and the base seeds themselves, with the seed-scatter bound
# 2 s sqrt(1 + 1/n) as a dashed line. H is left out (a different flow, not an error: see the table).
for c in sa-flow sa-plug; do
    sqlite3 -separator ' ' "$out" "SELECT p.mps, abs(p.dv_pct), replace(p.label, ' ', '') FROM sa_pareto p
        WHERE p.campaign = '$c' AND p.choice IN ('dt', 'L', 'base', 'skin') ORDER BY p.mps" > "$work/$c.dat"
    sqlite3 -separator ' ' "$out" "SELECT p.mps, abs(p.dv_pct) FROM sa_pareto p
        WHERE p.campaign = '$c' AND p.choice = 'seed' ORDER BY p.mps" > "$work/$c-seeds.dat"
    sqlite3 "$out" "SELECT 200 * sd_v_s * sqrt(1 + 1.0 / n) / v_s FROM sa_scatter WHERE campaign = '$c'" > "$work/$c.thr"
done
panel() { # panel CAMPAIGN TITLE: the gnuplot commands of one panel (an empty one while it has no runs)
    local c=$1 title=$2 thr
    thr=$(cat "$work/$c.thr")
    echo "set title \"$title\""
    if [ ! -s "$work/$c.dat" ]; then
        echo "unset arrow 1; set xrange [1000:100000]; set yrange [0:1]; plot NaN title 'no finished runs yet'"
        return
    fi
    echo "set xrange [1000:30000]; set yrange [0:*]; set offsets 0, 0, graph 0.3, 0"
    if [ -n "$thr" ]; then echo "set arrow 1 from graph 0, first $thr to graph 1, first $thr nohead dt 2 lc rgb 'gray40'"
    else echo "unset arrow 1"; fi
    echo "plot '$work/$c.dat' u 1:2 w p pt 7 ps 1.3 lc rgb '#1f77b4' title 'one choice changed', \\"
    echo "     '' u 1:2:3 w labels offset 0,0.9 font ',8' notitle, \\"
    echo "     '$work/$c-seeds.dat' u 1:2 w p pt 6 ps 1.3 lc rgb 'gray40' title 'base seeds (dashed: 2 s (1 + 1/n)^(1/2))'"
}
{
    echo 'set terminal pngcairo size 1100,480 font ",10" noenhanced'
    echo "set output '$outdir/pareto.png'"
    echo 'set multiplot layout 1,2 title "Speed against error: one choice at a time from the base (units: d, (d/g)^1/2; cost in 10^6 particle-steps)"'
    echo 'set logscale x; set xlabel "cost of one result (10^6 particle-steps)"; set ylabel "|v^s - base mean| / base mean (%)"; set key top left reverse Left'
    panel sa-flow "cohesionless, theta 27, 8 x 8 x 12"
    panel sa-plug "cohesive plug, N_c 92.83, theta 29, 8 x 8 x 16"
    echo 'unset multiplot'
} > "$work/pareto.gp"
gnuplot "$work/pareto.gp"
"$build/sweep" render "$doc/study.md.in" --db "$out" --out "$outdir/study.md"
echo "speed-accuracy.sh: wrote $outdir/study.md and $outdir/pareto.png from $out"
