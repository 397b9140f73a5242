#!/bin/sh
# Benchmark of the FE reference at the default level (a script, never a test):
#   1. one 24-position period from nothing: both gear bodies meshed, assembled by ccx, factorised
#      and condensed (stored in OUT/bodies), then 24 contact solves;
#   2. a further wear state (N = 2.25e5, wear as separation): the bodies come from the store;
#   3. a dense 360-position period on the stored bodies.
#
#   bench/fem_period.sh [CASE] [OUT] [JOBS] [GEARVAL FEM OPTIONS...]
#     CASE  case file            (default cases/chen2021.toml)
#     OUT   output directory     (default /tmp/gearval_fem_bench)
#     JOBS  concurrent solves    (default 2 = the cores of the reference machine)
#
# Prints each phase's wall time, the bodies' time split (mesh, ccx, matrix reading, factorisation,
# condensation, ccx check) and ccx's peak memory per body, the contact solves' time, and the
# largest resident set of any one process (/usr/bin/time). Targets: phase 1 <= 20 s, phase 2
# <= 5 s, phase 3 <= 60 s, peak memory <= 0.5 GB.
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
phase() {  # name, then gearval fem arguments
  name=$1
  shift
  start=$(date +%s.%N)
  /usr/bin/time -v -o "$out/$name.time.txt" "$gearval" fem "$case_file" --out "$out/$name" \
    --body-store "$out/bodies" -j "$jobs" "$@" > "$out/$name.stdout.txt" 2> "$out/$name.stderr.txt" ||
    echo "fem_period.sh: gearval fem exited $? (see $out/$name.stderr.txt)"
  end=$(date +%s.%N)
  awk -v s="$start" -v e="$end" -v n="$name" 'BEGIN { printf "%s: %.1f s wall\n", n, e - s }'
  tail -1 "$out/$name.stdout.txt"
  awk -F, 'NR > 1 { n++; t += $5; if ($5 > tmax) tmax = $5 }
           END { printf "  contact solves: %d, mean %.2f s, max %.2f s\n", n, t / n, tmax }' "$out/$name/tvms_fem_timing.csv"
  grep -E "Maximum resident" "$out/$name.time.txt" | sed 's/^\s*/  /'
}
phase period_24 --positions 24 "$@"
echo "  bodies:"
sed 's/^/    /' "$out"/bodies/work/*/bodies.txt
phase wear_state --positions 24 --cycles 225000 "$@"
phase period_360 --positions 360 "$@"
