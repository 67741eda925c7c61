#!/usr/bin/env bash
# Times the wobble CLI commands of docs/performance.md (release build), min of N runs each,
# with the load average before each command (the machine is shared: compare runs made at
# similar load; the CPU time, user + system, depends less on it). Usage:
# benches/time-cli.sh [N] [WOBBLE_BINARY]  (defaults: 3, a release build of this checkout in
# $CARGO_TARGET_DIR or target/). Output: one line per command,
# "min_wall_s  min_cpu_s  runs  load  command". Writes only into a temporary folder, removed
# at the end.
set -euo pipefail
n=${1:-3}
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${2:-}
if [[ -z "$bin" ]]; then
    (cd "$root" && cargo build --release -q -p wobble-cli)
    bin="${CARGO_TARGET_DIR:-$root/target}/release/wobble"
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"

time_cmd() {
    local best="" cpu="" load
    load=$(cut -d' ' -f1 /proc/loadavg)
    for ((k = 0; k < n; k++)); do
        local t0 t1 dt c
        t0=$(date +%s.%N)
        /usr/bin/time -o "$work/cpu" -f "%U %S" "$bin" "$@" >/dev/null 2>&1
        c=$(tail -1 "$work/cpu")
        t1=$(date +%s.%N)
        dt=$(echo "$t1 - $t0" | bc -l)
        c=$(echo "$c" | awk '{print $1 + $2}')
        if [[ -z "$best" ]] || (($(echo "$dt < $best" | bc -l))); then best=$dt; fi
        if [[ -z "$cpu" ]] || (($(echo "$c < $cpu" | bc -l))); then cpu=$c; fi
    done
    printf '%8.3f  %8.3f  %d  %5s  wobble %s\n' "$best" "$cpu" "$n" "$load" "$*"
}

echo "# min wall-clock and min CPU (user + system) seconds of $n runs; load = 1-min load average before; $(nproc) cores"
# chart: cost ∝ grid points (root count per point, CSV per point; --abscissa adds the
# rightmost root per point)
for pts in 250 500 1000; do
    time_cmd chart --model delayed-pd --case E.1 --x P:0:100:$pts --y D:0:40:$pts --out chart$pts
done
if "$bin" chart --help | grep -q -- --abscissa; then # (builds before it computed it always)
    time_cmd chart --model delayed-pd --case E.1 --x P:0:100:1000 --y D:0:40:1000 --abscissa --out chartabs
fi
time_cmd chart --model delayed-pd --case E.1 --x P:0:100:1000 --y D:0:40:1000 --format parquet --out chartpq
# simulate: cost ∝ steps ∝ t_end
for t in 20 200 2000 20000; do
    time_cmd simulate --case E.1 --t-end $t --json
done
# basin: cost ∝ points × simulations per point (warm start vs the full search)
time_cmd basin --case E.1 --set tau=0.1 --x V:2.3:3.3:50 --y P:60:120:50 --max-push 6 --quiet --out basin50
time_cmd basin --case E.1 --set tau=0.1 --x V:2.3:3.3:50 --y P:60:120:50 --max-push 6 --quiet --exhaustive --out basin50x
if [[ "${FULL:-0}" == 1 ]]; then
    time_cmd basin --case E.1 --set tau=0.1 --x V:2.3:3.3:200 --y P:60:120:200 --max-push 6 --quiet --out basin200
fi
# reproduce: the report (its jobs in parallel)
time_cmd reproduce --out report
