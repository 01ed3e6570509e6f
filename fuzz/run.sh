#!/usr/bin/env bash
# fuzz/run.sh: build the libFuzzer targets and run each in turn (`make fuzz`).
#
#   bash fuzz/run.sh [TARGET...]        build, then fuzz each TARGET (default: params campaign summary)
#   bash fuzz/run.sh build              build only
#   bash fuzz/run.sh replay FILE...     build, then run every target once on each FILE (reproduce a finding)
#   bash fuzz/run.sh snapshot [DEM]     rewrite fuzz/describe_snapshot.h from `DEM SCENE --describe`
#   bash fuzz/run.sh coverage [TARGET...]  line coverage of the project sources by the corpora so far
#                                       (a -fprofile-instr-generate build run once over them; llvm-cov report)
#
# Environment:
#   FUZZ_SECONDS  seconds per target (default 600)
#   FUZZ_BUILD    where the binaries go (default build-fuzz, relative to the repository root)
#   FUZZ_WORK     working corpus, artifacts, logs and libFuzzer's job files (default
#                 ${TMPDIR:-/tmp}/cohesim-fuzz-$USER)
#   FUZZ_CAMPAIGN_LINES=0  fuzz_campaign checks only the first line of an error report (see fuzz_campaign.c)
#   CLANG         the compiler (default clang; needs libFuzzer: Debian packages clang, libclang-rt-14-dev)
#   DEM           a built dem, for the describe-snapshot freshness check (default build/dem when present)
#
# Targets (each links only the project sources it needs, never a main.c):
#   params    fuzz_params.c   + solver/params.c solver/util.c solver/alloc.c
#   campaign  fuzz_campaign.c + orchestrator/{campaign,demdesc,ydoc,xalloc,proc,sha256}.c solver/alloc.c
#   summary   fuzz_summary.c  + solver/summary.c solver/atomic.c solver/util.c solver/alloc.c
# Built with -fsanitize=fuzzer,address,undefined (UBSan fatal). Fuzzing runs niced, one target at a time, in
# libFuzzer's fork mode with crashes, timeouts and OOMs ignored so that a finding does not end the run; every
# finding is saved under $FUZZ_WORK/artifacts/TARGET/ (crash-*, timeout-*, oom-*). The seed corpus is
# fuzz/corpus/TARGET (committed, read only); new inputs go to $FUZZ_WORK/corpus/TARGET.
# Exit status: 0 when no target produced a finding, 1 when one did, 2 when the build failed.
set -u
ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT" || exit 2
SECONDS_EACH=${FUZZ_SECONDS:-600}
OUTDIR=${FUZZ_BUILD:-build-fuzz}/fuzz
case $OUTDIR in /*) ;; *) OUTDIR="$ROOT/$OUTDIR" ;; esac
WORK=${FUZZ_WORK:-${TMPDIR:-/tmp}/cohesim-fuzz-${USER:-$(id -un)}}
CLANG=${CLANG:-clang}
ALL_TARGETS="params campaign summary"

sources_of() {
    case $1 in
    params) echo fuzz/fuzz_params.c solver/params.c solver/util.c solver/alloc.c ;;
    campaign) echo fuzz/fuzz_campaign.c orchestrator/campaign.c orchestrator/demdesc.c orchestrator/ydoc.c \
        orchestrator/xalloc.c orchestrator/proc.c orchestrator/sha256.c solver/alloc.c ;;
    summary) echo fuzz/fuzz_summary.c solver/summary.c solver/atomic.c solver/util.c solver/alloc.c ;;
    *) return 1 ;;
    esac
}
maxlen_of() { case $1 in params) echo 2048 ;; *) echo 8192 ;; esac; }

# snapshot: the describe tables embedded in fuzz_campaign (C string literals, one per scene)
describe_c() { # DEM SCENE -> the describe text as a C string literal, one source line per YAML line
    "$1" "$2" --describe | sed -e 's/\\/\\\\/g' -e 's/"/\\"/g' -e 's/^/    "/' -e 's/$/\\n"/'
}
if [ "${1:-}" = snapshot ]; then
    dem=${2:-${DEM:-build/dem}}
    [ -x "$dem" ] || { echo "fuzz/run.sh snapshot: no dem at $dem (give its path)" >&2; exit 2; }
    {
        echo "/* describe_snapshot.h: \`dem SCENE --describe\` for every scene, fixed for fuzz_campaign.c."
        echo " * Written by \`bash fuzz/run.sh snapshot DEM\` from: $("$dem" --version | sed 's/\*\//* \//g'). */"
        echo "#ifndef FUZZ_DESCRIBE_SNAPSHOT_H"
        echo "#define FUZZ_DESCRIBE_SNAPSHOT_H"
        for s in collision incline ramp pile; do
            echo "#define DESCRIBE_$(echo "$s" | tr a-z A-Z) \\"
            describe_c "$dem" "$s" | sed 's/$/ \\/'
            echo '    ""'
        done
        echo "#endif"
    } >fuzz/describe_snapshot.h.tmp && mv fuzz/describe_snapshot.h.tmp fuzz/describe_snapshot.h
    echo "wrote fuzz/describe_snapshot.h from $dem"
    exit 0
fi

# --- build -------------------------------------------------------------------------------------------
if ! command -v "$CLANG" >/dev/null 2>&1; then
    echo "fuzz/run.sh: $CLANG not found (apt-get install clang libclang-rt-14-dev)" >&2
    exit 2
fi
mkdir -p "$OUTDIR" "$WORK"
probe="$WORK/probe.c"
printf '#include <stddef.h>\n#include <stdint.h>\nint LLVMFuzzerTestOneInput(const uint8_t *d, size_t n);\n'\
'int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { (void)d; (void)n; return 0; }\n' >"$probe"
if ! "$CLANG" -fsanitize=fuzzer,address,undefined "$probe" -o "$WORK/probe" 2>"$WORK/probe.err"; then
    echo "fuzz/run.sh: $CLANG cannot link -fsanitize=fuzzer (install libclang-rt-14-dev):" >&2
    cat "$WORK/probe.err" >&2
    exit 2
fi
YAML_CFLAGS=$(pkg-config --cflags yaml-0.1)
YAML_LIBS=$(pkg-config --libs yaml-0.1)
CFLAGS="-std=c11 -D_GNU_SOURCE -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined
        -fno-sanitize-recover=undefined -Wall -Wextra -Isolver -Iorchestrator -Ifuzz $YAML_CFLAGS
        -DCOHESIM_VERSION=\"0.1.0\" -DCOHESIM_GIT=\"fuzz\" -DCOHESIM_CC=\"clang\" -DCOHESIM_CFLAGS=\"fuzz\""
build_one() { # target -> $OUTDIR/fuzz_TARGET, rebuilt when a source is newer
    local t=$1 bin="$OUTDIR/fuzz_$1" srcs s stale=0
    srcs=$(sources_of "$t") || { echo "fuzz/run.sh: unknown target '$t' ($ALL_TARGETS)" >&2; return 1; }
    [ -x "$bin" ] || stale=1
    for s in $srcs solver/*.h orchestrator/*.h fuzz/*.h; do [ "$s" -nt "$bin" ] && stale=1; done
    [ $stale -eq 1 ] || return 0
    echo "build $bin"
    # shellcheck disable=SC2086
    "$CLANG" $CFLAGS $srcs -o "$bin" $YAML_LIBS -lm
}
if [ "${1:-}" = coverage ]; then
    shift
    LLVM_COV=${LLVM_COV:-llvm-cov} LLVM_PROFDATA=${LLVM_PROFDATA:-llvm-profdata}
    mkdir -p "$OUTDIR/cov"
    for t in ${*:-$ALL_TARGETS}; do
        srcs=$(sources_of "$t") || { echo "fuzz/run.sh: unknown target '$t'" >&2; exit 2; }
        bin="$OUTDIR/cov/fuzz_$t"
        # shellcheck disable=SC2086
        "$CLANG" ${CFLAGS/fuzzer,address,undefined/fuzzer} -fprofile-instr-generate -fcoverage-mapping $srcs -o "$bin" $YAML_LIBS -lm ||
            exit 2
        rm -f "$WORK/cov-$t".prof*
        mkdir -p "$WORK/corpus/$t"
        (cd "$WORK" && LLVM_PROFILE_FILE="$WORK/cov-$t.profraw" "$bin" -runs=0 "$WORK/corpus/$t" "$ROOT/fuzz/corpus/$t" \
            >"$WORK/cov-$t.log" 2>&1)
        "$LLVM_PROFDATA" merge -sparse "$WORK/cov-$t.profraw" -o "$WORK/cov-$t.profdata" || exit 2
        echo "== $t: $(ls "$WORK/corpus/$t" "$ROOT/fuzz/corpus/$t" | wc -l) inputs"
        # shellcheck disable=SC2046
        "$LLVM_COV" report "$bin" -instr-profile="$WORK/cov-$t.profdata" $(echo "$srcs" | tr ' ' '\n' | grep -v '^fuzz/')
    done
    exit 0
fi
if [ "${1:-}" = build ] || [ "${1:-}" = replay ]; then TARGETS=$ALL_TARGETS; else TARGETS=${*:-$ALL_TARGETS}; fi
for t in $TARGETS; do build_one "$t" || exit 2; done
[ "${1:-}" = build ] && exit 0

if [ "${1:-}" = replay ]; then
    shift
    rc=0
    for t in $TARGETS; do
        "$OUTDIR/fuzz_$t" -runs=1 "$@" >"$WORK/replay-$t.log" 2>&1 || {
            rc=1
            echo "replay: fuzz_$t fails; log $WORK/replay-$t.log"
            grep -E 'ERROR|runtime error|abort|SUMMARY' "$WORK/replay-$t.log" | head -5
        }
    done
    [ $rc -eq 0 ] && echo "replay: no target fails on $# file(s)"
    exit $rc
fi

# snapshot freshness: fuzz_campaign types values against these tables
dem=${DEM:-build/dem}
if [ -x "$dem" ] && echo " $TARGETS " | grep -q " campaign "; then
    for s in collision incline ramp pile; do
        if ! diff -q <(describe_c "$dem" "$s") \
            <(sed -n "/^#define DESCRIBE_$(echo "$s" | tr a-z A-Z) /,/^    \"\"\$/p" fuzz/describe_snapshot.h |
                sed -e '1d' -e '$d' -e 's/ \\$//') >/dev/null; then
            echo "fuzz/run.sh: warning: fuzz/describe_snapshot.h differs from \`$dem $s --describe\`;" \
                "refresh it with: bash fuzz/run.sh snapshot $dem" >&2
            break
        fi
    done
fi

# --- fuzz --------------------------------------------------------------------------------------------
found=0
for t in $TARGETS; do
    corpus="$WORK/corpus/$t" art="$WORK/artifacts/$t/" log="$WORK/$t.log"
    mkdir -p "$corpus" "$art"
    dict=()
    [ -f "fuzz/$t.dict" ] && dict=(-dict="fuzz/$t.dict")
    before=$(ls "$art" | wc -l)
    echo "fuzz $t for ${SECONDS_EACH}s (log $log)"
    # fork mode keeps its job files under TMPDIR: keep them in the work folder
    mkdir -p "$WORK/tmp"
    TMPDIR="$WORK/tmp" nice -n 19 "$OUTDIR/fuzz_$t" -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
        -max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=2048 -max_len="$(maxlen_of "$t")" \
        -artifact_prefix="$art" "${dict[@]}" "$corpus" "fuzz/corpus/$t" >"$log" 2>&1
    stats=$(grep -E '^#[0-9]+: cov:' "$log" | tail -1)
    after=$(ls "$art" | wc -l)
    echo "  last stats: ${stats:-none (see the log)}"
    echo "  corpus: $(ls "$corpus" | wc -l) inputs; findings this run: $((after - before)) (total in $art: $after)"
    [ "$after" -gt "$before" ] && found=1
done
exit $found
