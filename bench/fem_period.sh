#!/bin/sh
# Benchmark: one full mesh period of the FE reference (24 positions) at the default level.
#
#   bench/fem_period.sh [CASE] [OUT] [JOBS] [GEARVAL FEM OPTIONS...]
#     CASE  case file            (default cases/chen2021.toml)
#     OUT   output directory     (default /tmp/gearval_fem_bench)
#     JOBS  concurrent solves    (default 2 = the cores of the reference machine)
#     e.g.  bench/fem_period.sh cases/chen2021.toml /tmp/b 2 --contact-solver condensed
#
# Prints the wall time of the whole period, the per-solve wall time and peak memory (ccx's own
# max RSS from getrusage, in tvms_fem_timing.csv) and /usr/bin/time's view of the whole run.
# Targets (issue 5): <= 5 min wall per period, <= 1 GB peak memory per solve.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
case_file=${1:-$here/cases/chen2021.toml}
out=${2:-/tmp/gearval_fem_bench}
jobs=${3:-2}
[ $# -gt 3 ] && shift 3 || set --
gearval=${GEARVAL:-$here/build/harness/gearval}
[ -x "$gearval" ] || { echo "fem_period.sh: $gearval not built (set GEARVAL=path)" >&2; exit 2; }
rm -rf "$out"
mkdir -p "$out"
start=$(date +%s.%N)
/usr/bin/time -v -o "$out/time.txt" "$gearval" fem "$case_file" --out "$out" --positions 24 -j "$jobs" "$@" \
  > "$out/stdout.txt" 2> "$out/stderr.txt" || echo "fem_period.sh: gearval fem exited $? (see $out/stderr.txt)"
end=$(date +%s.%N)
tail -1 "$out/stdout.txt"
awk -v s="$start" -v e="$end" 'BEGIN { printf "period wall time: %.1f s (%d positions, -j %s)\n", e - s, 24, "'"$jobs"'" }'
awk -F, 'NR > 1 { n++; t += $5; if ($5 > tmax) tmax = $5; if ($7 > m) m = $7; nodes = $4 }
         END { printf "per solve: mean %.1f s, max %.1f s, peak ccx RSS %.0f MB, %d nodes (last)\n", t / n, tmax, m, nodes }' \
  "$out/tvms_fem_timing.csv"
grep -E "Maximum resident|Elapsed" "$out/time.txt"
