#!/usr/bin/env bash
# The fuzz campaign of sidenotch: every target under fuzz_targets/ with libFuzzer
# (cargo-fuzz, nightly toolchain), seeded from the project's committed inputs.
#
#   fuzz/run.sh                 # every target, the default budgets below
#   fuzz/run.sh config 60       # one target for 60 s
#
# A run stops at RUNS executions or SECONDS seconds, whichever comes first. A crash, a
# panic or a hang (> 2 s for one input: -timeout=2) stops the target; its input is left
# in fuzz/artifacts/<target>/. Keep a found input as a regression: copy it to
# fuzz/regressions/<target>/ (the ordinary tests replay that folder,
# crates/harness/tests/replay.rs), fix the bug, rerun. Results: fuzz/results.md.
set -euo pipefail
cd "$(dirname "$0")"

command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
TOOLCHAIN=${TOOLCHAIN:-nightly}

readers=(config measurements curve units gcode wide)
declare -A runs=([config]=2000000 [measurements]=2000000 [curve]=2000000 [units]=3000000 [gcode]=2000000 [wide]=2000000 [solver]=1000000 [calibrate]=100000)
declare -A seconds=([config]=240 [measurements]=600 [curve]=450 [units]=200 [gcode]=300 [wide]=600 [solver]=600 [calibrate]=600)

seed() {
    local t=$1 dir=corpus/$1
    mkdir -p "$dir"
    case $t in
        config) cp ../configs/*.toml ../configs/examples/*.toml ../tests/corpus/*.toml "$dir"/ 2>/dev/null || true ;;
        measurements) cp ../docs/tutorial/*.csv "$dir"/ 2>/dev/null || true; cp ../tests/corpus/*.csv "$dir"/ 2>/dev/null || true ;;
        curve) cp ../configs/examples/*.csv ../tests/corpus/curve-*.csv "$dir"/ 2>/dev/null || true ;;
        units) for u in 0:2:0.05 2N 500mN 180deg 3.14rad 12mm 1.2cm 2.3x2.0mm 4..10 -0.2:0.2:0.02 1,2,3; do printf '%s' "$u" > "$dir/$(echo "$u" | tr -c 'a-zA-Z0-9' _)"; done ;;
        gcode) cp ../results/export/*/*.nc "$dir"/ 2>/dev/null || true ;;
        solver) head -c 64 /dev/zero > "$dir/zero" ;;
        wide|calibrate) cp ../fuzz/regressions/"$t"/* "$dir"/ 2>/dev/null || true ;;
    esac
}

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then targets=("${readers[@]}" solver calibrate); fi
if [ ${#targets[@]} -eq 2 ] && [[ ${targets[1]} =~ ^[0-9]+$ ]]; then
    seconds[${targets[0]}]=${targets[1]}; targets=("${targets[0]}")
fi

cargo +"$TOOLCHAIN" fuzz build -O
out=results.md
header() {
    echo "# Fuzz campaign"
    echo
    echo "Command: \`fuzz/run.sh\` (libFuzzer via cargo-fuzz on $(cargo +"$TOOLCHAIN" --version | cut -d' ' -f1-2), -timeout=2 s per input, one target at a time on a $(nproc)-core machine). One row per target: its latest run (date, executions, time, crashes or hangs, corpus size)."
    echo
    echo "| target | date | executions | seconds | executions/s | crashes or hangs | corpus entries |"
    echo "|---|---|---:|---:|---:|---:|---:|"
}
[ -f "$out" ] || header > "$out"
for t in "${targets[@]}"; do
    seed "$t"
    log=$(mktemp)
    set +e
    cargo +"$TOOLCHAIN" fuzz run -O "$t" "corpus/$t" -- \
        -runs="${runs[$t]}" -max_total_time="${seconds[$t]}" -timeout=2 -rss_limit_mb=4096 \
        -max_len=4096 -print_final_stats=1 >"$log" 2>&1
    rc=$?
    set -e
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
    rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
    crashes=$(ls artifacts/"$t" 2>/dev/null | wc -l)
    entries=$(ls "corpus/$t" | wc -l)
    elapsed=$(( ${execs:-0} / ( ${rate:-1} > 0 ? ${rate:-1} : 1 ) ))
    row="| $t | $(date -u +%Y-%m-%d) | ${execs:-?} | ${elapsed} | ${rate:-?} | ${crashes} (exit $rc) | ${entries} |"
    { grep -v "^| $t |" "$out"; echo "$row"; } > "$out.new" && mv "$out.new" "$out"
    echo "$t: ${execs:-?} executions, exit $rc, artifacts: ${crashes}"
    tail -5 "$log"
    rm -f "$log"
done
echo "wrote fuzz/$out"
