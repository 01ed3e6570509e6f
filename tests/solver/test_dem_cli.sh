#!/usr/bin/env bash
# test_dem_cli.sh: the command-line contract of $BUILD/dem (schema/dem-cli.md, DESIGN "CLI contract"):
# --version and --help, `dem SCENE --describe` as YAML listing every parameter (checked against the
# `params` file a run writes and against `dem SCENE --help`), bad values refused with status 2 and a message
# naming the parameter and its range, a collision run writing params and summary.yaml with the DESIGN keys,
# and an explicit --dt beyond the stability bound refused with status 2. Run by tests/run.sh (BUILD and
# COHESIM_ROOT exported). Scratch files live in a private temporary directory, removed at exit.
set -u
source "$COHESIM_ROOT/tests/lib.sh"
DEM="$BUILD/dem"
TMP=$(mktemp -d "${TMPDIR:-/tmp}/cohesim-cli.XXXXXX")
trap 'rm -rf "$TMP"' EXIT

# run_dem NAME args...: runs dem, keeps status in $RC, stdout in $TMP/NAME.out, stderr in $TMP/NAME.err
run_dem() {
    local name=$1; shift
    "$DEM" "$@" >"$TMP/$name.out" 2>"$TMP/$name.err"; RC=$?
}

have_yaml=0
python3 -c 'import yaml' 2>/dev/null && have_yaml=1

# --- --version, --help -------------------------------------------------------------------------------
run_dem version --version
check "--version exits 0" test "$RC" -eq 0
check "--version prints 'dem X.Y.Z (git ...)'" grep -Eq '^dem [0-9]+\.[0-9]+\.[0-9]+ \(git ' "$TMP/version.out"
VERSION=$(sed -E 's/^dem ([^ ]+) .*/\1/' "$TMP/version.out")
run_dem help --help
check "--help exits 0" test "$RC" -eq 0
check "--help shows usage and the exit statuses" \
    bash -c "grep -q 'usage' '$TMP/help.out' && grep -q '3 numerical' '$TMP/help.out'"
run_dem noscene bogus-scene --v 1
check "unknown scene exits 2" test "$RC" -eq 2

# --- --describe ------------------------------------------------------------------------------------------
for scene in collision incline; do
    run_dem "describe_$scene" "$scene" --describe
    check "$scene --describe exits 0" test "$RC" -eq 0
    run_dem "help_$scene" "$scene" --help
    check "$scene --help exits 0" test "$RC" -eq 0
    grep -E '^  - name: ' "$TMP/describe_$scene.out" | sed 's/^  - name: //' | sort >"$TMP/names_$scene"
    check "$scene --describe lists parameters" test "$(wc -l <"$TMP/names_$scene")" -ge 10
    missing=$(while read -r nm; do grep -q -- "--$nm " "$TMP/help_$scene.out" || echo "$nm"; done <"$TMP/names_$scene")
    check "$scene --help lists every --describe parameter${missing:+ (missing: $missing)}" test -z "$missing"
    if [ "$have_yaml" -eq 1 ]; then
        check "$scene --describe is YAML with name/type/unit/default/help per parameter and defaults in range" \
            python3 - "$TMP/describe_$scene.out" "$scene" <<'EOF'
import sys, yaml
doc = yaml.safe_load(open(sys.argv[1]))
assert doc["scene"] == sys.argv[2], doc.get("scene")
assert isinstance(doc["dem_version"], str)
for p in doc["params"]:
    for k in ("name", "type", "unit", "default", "help"):
        assert k in p, (p.get("name"), k)
    assert p["type"] in ("double", "int", "choice", "string"), p
    if p["type"] == "choice":
        assert p["default"] in p["choices"], p
    elif "min" in p and "max" in p:
        lo, hi, d = float(p["min"]), float(p["max"]), float(p["default"])
        assert lo <= d <= hi, p
        if p.get("min_exclusive"):
            assert d > lo, p
EOF
    fi
done

# --- bad values: status 2, message names the parameter and the allowed range ----------------------------
bad_value() { # description, expected text..., --, dem args...
    local what=$1; shift
    local want=()
    while [ "$1" != "--" ]; do want+=("$1"); shift; done
    shift
    run_dem bad "$@"
    local okmsg=1 w
    for w in "${want[@]}"; do grep -qF -- "$w" "$TMP/bad.err" || okmsg=0; done
    if [ "$RC" -eq 2 ] && [ "$okmsg" -eq 1 ]; then ok "$what: exit 2, '$(head -1 "$TMP/bad.err")'"
    else fail "$what: exit $RC, stderr '$(head -1 "$TMP/bad.err")' (wanted: ${want[*]})"; fi
}
bad_value "--kn -1" "--kn" "-1" "(0, 1e+12]" -- collision --kn -1
bad_value "--Q 0" "--Q" "(0, inf]" -- collision --Q 0
bad_value "--theta 95 (incline)" "--theta" "95" "[0, 89.99]" -- incline --check --theta 95
bad_value "--polydispersity 2 (incline)" "--polydispersity" "[0, 0.5]" -- incline --check --polydispersity 2
bad_value "--kn abc" "--kn" "abc" "not a number" -- collision --kn abc
bad_value "unknown key --bogus" "--bogus" "unknown parameter" -- collision --bogus 1
bad_value "--theta for the collision scene (not one of its parameters)" "--theta" -- collision --theta 95
bad_value "--v without a value" "--v" -- collision --v
run_dem bad_out collision --out "$TMP/badrun" --kn -1
check "a refused value writes no summary.yaml" test ! -e "$TMP/badrun/summary.yaml"
run_dem check_ok collision --check --v 1
check "collision --check with good values exits 0" test "$RC" -eq 0

# --- a collision run -------------------------------------------------------------------------------------
RUN="$TMP/run"
run_dem run collision --out "$RUN" --v 1
check "collision --out DIR --v 1 exits 0 (stderr: $(head -c 200 "$TMP/run.err"))" test "$RC" -eq 0
check "run wrote DIR/params" test -s "$RUN/params"
check "run wrote DIR/summary.yaml" test -s "$RUN/summary.yaml"
check "params records v = 1 and the scene" bash -c "grep -Eq '^v: 1$' '$RUN/params' && grep -Eq '^scene: \"?collision' '$RUN/params'"
keys="scene model n_grains steps sim_time wall_s particle_steps_per_s dem_version restitution contact_time max_overlap stuck"
missing=""
for k in $keys; do grep -Eq "^$k: " "$RUN/summary.yaml" || missing="$missing $k"; done
check "summary.yaml has every DESIGN key${missing:+ (missing:$missing)}" test -z "$missing"
if [ "$have_yaml" -eq 1 ]; then
    check "summary values: collision, hooke_jkr, 2 grains, not stuck, e(Q=8.7) within 1%, version = --version" \
        python3 - "$RUN/summary.yaml" "$VERSION" <<'EOF'
import math, sys, yaml
s = yaml.safe_load(open(sys.argv[1]))
assert s["scene"] == "collision" and s["model"] == "hooke_jkr", s
assert s["n_grains"] == 2 and s["stuck"] == 0 and s["steps"] > 0, s
e = math.exp(-math.pi / math.sqrt(8 * 8.70 ** 2 - 1))
assert abs(s["restitution"] / e - 1) < 0.01, (s["restitution"], e)
tc = math.pi / math.sqrt(2 * 2e5 - (math.sqrt(2e5) / 8.70) ** 2 / 4)
assert abs(s["contact_time"] / tc - 1) < 0.01, (s["contact_time"], tc)
assert str(s["dem_version"]) == sys.argv[2], (s["dem_version"], sys.argv[2])
assert s["wall_s"] >= 0 and s["particle_steps_per_s"] >= 0 and s["sim_time"] > 0
EOF
    check "every params line is YAML and every --describe parameter is in params" \
        python3 - "$RUN/params" "$TMP/names_collision" <<'EOF'
import sys, yaml
p = yaml.safe_load(open(sys.argv[1]))
names = [l.strip() for l in open(sys.argv[2]) if l.strip()]
missing = [n for n in names if n not in p]
assert not missing, missing
EOF
fi

# --- explicit --dt beyond the stability bound ------------------------------------------------------------
run_dem bigdt collision --out "$TMP/bigdt" --dt 0.01
check "--dt 0.01 exits 2" test "$RC" -eq 2
check "--dt refusal names --dt and the stability bound ($(head -1 "$TMP/bigdt.err"))" \
    bash -c "grep -q -- '--dt' '$TMP/bigdt.err' && grep -q 'stability' '$TMP/bigdt.err'"
check "--dt refusal writes no summary.yaml" test ! -e "$TMP/bigdt/summary.yaml"
run_dem okdt collision --out "$TMP/okdt" --dt 1e-5 --v 1
check "--dt 1e-5 (stable) runs and exits 0" test "$RC" -eq 0

# --- --threads above the OpenMP runtime's thread limit: run on as many as it allows -------------------
# (a 500-grain incline, enough for threads; OMP_THREAD_LIMIT=1 once crashed the threaded list build)
OMP_THREAD_LIMIT=1 run_dem tlimit incline --out "$TMP/tlimit" --Lx 10 --Ly 10 --H 6 --t-max 0.3 --t-collapse 0.1 \
    --window 0.1 --t-avg 0.1 --threads 2
check "--threads 2 under OMP_THREAD_LIMIT=1 runs and exits 0 (rc $RC)" test "$RC" -eq 0
check "--threads 2 under OMP_THREAD_LIMIT=1 writes summary.yaml" test -s "$TMP/tlimit/summary.yaml"

finish
