#!/usr/bin/env bash
# The default FE level is a measured choice. chen2021's shipped convergence study
# (reports/results/chen2021/convergence_solutions.csv, levels 0-4, six sentinels) must certify
# fem.level as the coarsest level with GCI <= 1 % at every sentinel: fails when the default or the
# study moves without the other. chen2021_c025's study is a recorded verdict: its two load-extended
# sentinels reach 1 % at no level up to 4 (fem/README.md), so the tool must say so, and this test
# fails (to be updated) the day that changes; so is its study with a 0.25 mm tip edge round. Also
# checks the warning for an uncertified level.
set -euo pipefail
gearval=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
study=$src/reports/results/chen2021/convergence_solutions.csv
"$gearval" fem "$src/cases/chen2021.toml" --convergence --from-solutions "$study" --out "$work/chen2021" \
  > "$work/chen2021.log" 2> "$work/chen2021.err"
line=$(grep "Coarsest level with GCI <= 1 % at every sentinel" "$work/chen2021.log") \
  || { echo "chen2021: no level certified:"; cat "$work/chen2021.log"; exit 1; }
[[ $line =~ sentinel:\ ([0-9]+)\ \(fem.level\ =\ ([0-9]+)\) ]] || { echo "unparsed: $line"; exit 1; }
[[ ${BASH_REMATCH[1]} == "${BASH_REMATCH[2]}" ]] \
  || { echo "chen2021: study certifies L${BASH_REMATCH[1]}, default fem.level = ${BASH_REMATCH[2]}"; exit 1; }
! grep -q "warning\|note" "$work/chen2021.err" || { cat "$work/chen2021.err"; exit 1; }
echo "chen2021: default fem.level = ${BASH_REMATCH[2]} is the coarsest certified level"

study=$src/reports/results/chen2021_c025/convergence_solutions.csv
"$gearval" fem "$src/cases/chen2021_c025.toml" --convergence --from-solutions "$study" --out "$work/c025" \
  > "$work/c025.log" 2> "$work/c025.err"
grep -q "No level reached GCI <= 1 % at every sentinel" "$work/c025.log" || { cat "$work/c025.log"; exit 1; }
grep -q "warning: fem.level = 2 is not certified by this study" "$work/c025.err" || { cat "$work/c025.err"; exit 1; }
# ... while its four kinematic-zone sentinels alone certify level 1 (GCI <= 0.69 %)
grep -v extended "$study" > "$work/c025_kinematic.csv"
"$gearval" fem "$src/cases/chen2021_c025.toml" --convergence --from-solutions "$work/c025_kinematic.csv" \
  --out "$work/c025k" > "$work/c025k.log" 2>&1
grep -q "level 1: largest GCI over 4 of 6 sentinels = 0.691 %" "$work/c025k.log" || { cat "$work/c025k.log"; exit 1; }
echo "chen2021_c025: recorded verdict holds (no level certified at the load-extended sentinels)"

# The same pair with a 0.25 mm tip edge round (model 0.5.0, tip_round_025/): still no level; the
# load-extended sentinel after theta_d keeps every level above 1 %, the other five certify level 2.
study=$src/reports/results/chen2021_c025/tip_round_025/convergence_solutions.csv
{ cat "$src/cases/chen2021_c025.toml"; printf '\n[mesh]\ntip_edge_radius_mm = 0.25\n'; } > "$work/round.toml"
"$gearval" fem "$work/round.toml" --convergence --from-solutions "$study" --out "$work/round" \
  > "$work/round.log" 2>&1
grep -q "No level reached GCI <= 1 % at every sentinel" "$work/round.log" || { cat "$work/round.log"; exit 1; }
grep -q "level 2: largest GCI over 6 of 6 sentinels = 2.053 %" "$work/round.log" || { cat "$work/round.log"; exit 1; }
grep -v extended_dtp_after_switch "$study" > "$work/round_five.csv"
"$gearval" fem "$work/round.toml" --convergence --from-solutions "$work/round_five.csv" --out "$work/round5" \
  > "$work/round5.log" 2>&1
grep -q "level 2: largest GCI over 5 of 6 sentinels = 0.854 %" "$work/round5.log" || { cat "$work/round5.log"; exit 1; }
echo "chen2021_c025, tip round 0.25 mm: recorded verdict holds (no level; 2.05 % at L2 after theta_d)"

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
