#!/usr/bin/env bash
# Requirement: the release gate on the shipped Table 1 results: `gearval compare` on the committed
# FE/wear outputs in reports/results/<case>/ reproduces comparison.csv byte for byte, and
# `gearval gate` with cases/<case>.gate.toml writes valid JUnit XML and
#   strict mode (default):  passes (exit 0): the release gate proper;
#   --recorded:             gives the verdict recorded in reports/results/<case>/gate_verdict.txt
#                           (exit 0 for PASS, 1 for FAIL/INCONCLUSIVE, the word itself must match):
#                           the shipped results, the code and the tolerances still agree.
# Usage: gate_shipped.sh GEARVAL PYTHON SOURCE_DIR CASE [--recorded]
set -euo pipefail
gearval=$1 python=$2 src=$3 case=$4 mode=${5:-strict}
shipped=$src/reports/results/$case
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$shipped"/*.csv "$work"/
rm -f "$work"/comparison*.csv
"$gearval" compare "$src/cases/$case.toml" --out "$work" >/dev/null
cmp "$work/comparison.csv" "$shipped/comparison.csv" || { echo "comparison.csv differs from the shipped one"; exit 1; }
rc=0
"$gearval" gate "$work" --tolerances "$src/cases/$case.gate.toml" --junit "$work/gate.xml" > "$work/gate.log" || rc=$?
cat "$work/gate.log"
"$python" -c "import xml.etree.ElementTree as E,sys; E.parse(sys.argv[1])" "$work/gate.xml"
if [ "$mode" = "--recorded" ]; then
  want=$(tr -d '[:space:]' < "$shipped/gate_verdict.txt")
  got=$(grep -o '^Gate [A-Z]*' "$work/gate.log" | awk '{print $2}')
  [ "$got" = "$want" ] || { echo "gate verdict $got, recorded $want"; exit 1; }
  case $want in PASS) [ "$rc" -eq 0 ] ;; *) [ "$rc" -eq 1 ] ;; esac || { echo "exit code $rc does not match $want"; exit 1; }
  exit 0
fi
exit $rc
