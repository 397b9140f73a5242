#!/usr/bin/env bash
# The default FE level is a measured choice. Both shipped convergence studies
# (reports/results/{chen2021,chen2021_c025}/convergence_solutions.csv, levels 0-4, six sentinels,
# tip edge radius 0.25 mm = the default) must certify fem.level as the coarsest level with
# GCI <= 1 % at every sentinel: fails when the default or a study moves without the other.
# The sharp-tip study of c* = 0.25 (model 0.4.0, mesh.tip_edge_radius_mm = 0; sharp_tip/) is a
# recorded verdict: its two load-extended sentinels reach 1 % at no level up to 4, the reason the
# default rounds the tip (fem/README.md). Also checks the warning for an uncertified level.
set -euo pipefail
gearval=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
for c in chen2021 chen2021_c025; do
  study=$src/reports/results/$c/convergence_solutions.csv
  "$gearval" fem "$src/cases/$c.toml" --convergence --from-solutions "$study" --out "$work/$c" \
    > "$work/$c.log" 2> "$work/$c.err"
  line=$(grep "Coarsest level with GCI <= 1 % at every sentinel" "$work/$c.log") \
    || { echo "$c: no level certified:"; cat "$work/$c.log"; exit 1; }
  [[ $line =~ sentinel:\ ([0-9]+)\ \(fem.level\ =\ ([0-9]+)\) ]] || { echo "unparsed: $line"; exit 1; }
  [[ ${BASH_REMATCH[1]} == "${BASH_REMATCH[2]}" ]] \
    || { echo "$c: study certifies L${BASH_REMATCH[1]}, default fem.level = ${BASH_REMATCH[2]}"; exit 1; }
  ! grep -q "warning\|note" "$work/$c.err" || { cat "$work/$c.err"; exit 1; }
  echo "$c: default fem.level = ${BASH_REMATCH[2]} is the coarsest certified level"
done

# The sharp tip corner (the analytical model's tooth) of c* = 0.25: no level certified.
study=$src/reports/results/chen2021_c025/sharp_tip/convergence_solutions.csv
{ cat "$src/cases/chen2021_c025.toml"; printf '\n[mesh]\ntip_edge_radius_mm = 0\n'; } > "$work/sharp.toml"
"$gearval" fem "$work/sharp.toml" --convergence --from-solutions "$study" --out "$work/sharp" \
  > "$work/sharp.log" 2> "$work/sharp.err"
grep -q "No level reached GCI <= 1 % at every sentinel" "$work/sharp.log" || { cat "$work/sharp.log"; exit 1; }
grep -q "warning: fem.level = 2 is not certified by this study" "$work/sharp.err" || { cat "$work/sharp.err"; exit 1; }
# ... while its four kinematic-zone sentinels alone certify level 1 (GCI <= 0.69 %)
grep -v extended "$study" > "$work/sharp_kinematic.csv"
"$gearval" fem "$work/sharp.toml" --convergence --from-solutions "$work/sharp_kinematic.csv" \
  --out "$work/sharpk" > "$work/sharpk.log" 2>&1
grep -q "level 1: largest GCI over 4 of 6 sentinels = 0.691 %" "$work/sharpk.log" || { cat "$work/sharpk.log"; exit 1; }
echo "chen2021_c025, sharp tip: recorded verdict holds (no level certified at the load-extended sentinels)"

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
