#!/usr/bin/env bash
# results.sh: rebuild docs/results.md and its figures from the shipped reproduction database.
#
#   scripts/results.sh [--build DIR] [--out DIR] [--db DB]
#
# 1. Restores docs/results/paper.sql.gz (the compact export of the reduced paper campaigns: jobs, attempts,
#    results, profiles; no derived tables) into a fresh DIR/results/paper.db (default DIR: build). With
#    --db DB, uses a copy of that database instead (a live campaign database: the copy is made with
#    sqlite3 .backup, which is consistent while a sweep is writing).
# 2. `sweep aggregate` on it (every derived table recomputed, docs/analysis.md).
# 3. `sweep report` into OUT/results/report (default OUT: docs): report.md and the PNG figures.
# 4. `sweep render docs/results.md.in` into OUT/results.md (default: docs/results.md).
# The test tests/orch/test_results.sh runs steps 1-4 into a temporary directory and compares the result
# with the committed docs/results.md byte for byte, so no number in it can go stale.
#
# Export (after a campaign ran, from the repository root):
#   scripts/results.sh --export paper.db     writes docs/results/paper.sql.gz from a campaign database
# Units in every table: length d, time (d/g)^1/2, velocity (g d)^1/2, force m g, stress m g/d^2.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="$root/build" out="$root/docs" db="" export=""
while [ $# -gt 0 ]; do
    case "$1" in
    --build) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --db) db="$2"; shift 2 ;;
    --export) export="$2"; shift 2 ;;
    *) echo "results.sh: unknown argument '$1' (see the header of $0)" >&2; exit 2 ;;
    esac
done
dump="$root/docs/results/paper.sql.gz"
command -v sqlite3 >/dev/null || { echo "results.sh: sqlite3 is needed (scripts/install-deps.sh)" >&2; exit 2; }

# The whole schema is exported (views included), and the rows of the raw tables a reproduction needs; the
# analysis tables are derived and rebuilt by `sweep aggregate`, and the lease/runner/event rows describe one
# machine's past runs and are left out.
raw_tables="meta campaigns campaign_revisions campaign_jobs param_columns jobs attempts results
            result_scalars job_profiles"

if [ -n "$export" ]; then
    [ -f "$export" ] || { echo "results.sh: no database $export" >&2; exit 2; }
    tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
    sqlite3 "$export" ".backup '$tmp/copy.db'"
    {
        # sweep checks the application id and schema version at open; a plain .dump does not keep them
        echo "PRAGMA application_id = $(sqlite3 "$tmp/copy.db" 'PRAGMA application_id');"
        echo "PRAGMA user_version = $(sqlite3 "$tmp/copy.db" 'PRAGMA user_version');"
        echo "BEGIN;"
        sqlite3 "$tmp/copy.db" ".schema" | grep -v '^CREATE TABLE sqlite_'
        for t in $raw_tables; do sqlite3 "$tmp/copy.db" ".mode insert $t" "SELECT * FROM $t"; done
        echo "COMMIT;"
    } | gzip -n -9 > "$tmp/paper.sql.gz"
    mkdir -p "$(dirname "$dump")" && mv "$tmp/paper.sql.gz" "$dump"
    echo "wrote $dump ($(stat -c %s "$dump") bytes)"
    exit 0
fi

sweep="$build/sweep"
[ -x "$sweep" ] || { echo "results.sh: $sweep not built (make)" >&2; exit 2; }
mkdir -p "$build/results" "$out/results"
work="$build/results/paper.db"
rm -f "$work" "$work-wal" "$work-shm"
if [ -n "$db" ]; then
    sqlite3 "$db" ".backup '$work'"
else
    [ -f "$dump" ] || { echo "results.sh: no export $dump" >&2; exit 2; }
    gzip -dc "$dump" | sqlite3 "$work"
fi
"$sweep" aggregate --db "$work"
rep="$out/results/report"
rm -rf "$rep.tmp"
"$sweep" report --db "$work" --out "$rep.tmp" >/dev/null
rm -rf "$rep" && mv "$rep.tmp" "$rep"
"$sweep" render "$root/docs/results.md.in" --db "$work" --out "$out/results.md.tmp"
# A figure `sweep report` did not draw (nothing to plot yet) is named, not shown as a broken image.
while IFS= read -r png; do
    [ -f "$out/$png" ] && continue
    name=$(basename "$png" .png)
    sed -i "s|^!\[\([^]]*\)\](${png//./\\.})$|*(Figure \1, \`$name\`: not drawn, nothing to plot in this database yet.)*|" \
        "$out/results.md.tmp"
done < <(grep -o '](results/report/[^)]*\.png)' "$out/results.md.tmp" | sed 's/^](//; s/)$//' | sort -u)
mv "$out/results.md.tmp" "$out/results.md"
echo "wrote $out/results.md and $rep/"
