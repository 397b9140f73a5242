#!/usr/bin/env bash
# The default FE level is a measured choice: for both Table 1 readings, the shipped convergence
# study (reports/results/<case>/convergence_solutions.csv, levels 0-4, six sentinels) must certify fem.level as
# the coarsest level with GCI <= 1 % at every sentinel. Fails when the default or the study moves
# without the other. Also checks the warning gearval prints for a level the study does not certify.
set -euo pipefail
gearval=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
for name in chen2021 chen2021_c025; do
  study=$src/reports/results/$name/convergence_solutions.csv
  "$gearval" fem "$src/cases/$name.toml" --convergence --from-solutions "$study" --out "$work/$name" \
    > "$work/$name.log" 2> "$work/$name.err"
  line=$(grep "Coarsest level with GCI <= 1 % at every sentinel" "$work/$name.log") \
    || { echo "$name: no level certified:"; cat "$work/$name.log"; exit 1; }
  [[ $line =~ sentinel:\ ([0-9]+)\ \(fem.level\ =\ ([0-9]+)\) ]] || { echo "unparsed: $line"; exit 1; }
  [[ ${BASH_REMATCH[1]} == "${BASH_REMATCH[2]}" ]] \
    || { echo "$name: study certifies L${BASH_REMATCH[1]}, default fem.level = ${BASH_REMATCH[2]}"; exit 1; }
  ! grep -q "warning\|note" "$work/$name.err" || { cat "$work/$name.err"; exit 1; }
  echo "$name: default fem.level = ${BASH_REMATCH[2]} is the coarsest certified level"
done

# A level below the certified one is flagged with the level to use; a finer one gets a note.
study=$src/reports/results/chen2021/convergence_solutions.csv
for lv in 1 3; do
  { cat "$src/cases/chen2021.toml"; printf '\n[fem]\nlevel = %s\n' "$lv"; } > "$work/L$lv.toml"
  "$gearval" fem "$work/L$lv.toml" --convergence --from-solutions "$study" --out "$work/L$lv" \
    > /dev/null 2> "$work/L$lv.err"
done
grep -q "warning: fem.level = 1 is not certified by this study (GCI > 1 % at a sentinel): set fem.level = 2" \
  "$work/L1.err" || { cat "$work/L1.err"; exit 1; }
grep -q "note: fem.level = 3 is certified, and so is the coarser level 2" "$work/L3.err" \
  || { cat "$work/L3.err"; exit 1; }
echo "default level certified OK"
