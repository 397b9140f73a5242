#!/usr/bin/env bash
# The default FE level is a measured choice, checked against the shipped convergence studies
# (reports/results/<case>/convergence_solutions.csv: README command 1's campaign, eight sentinels
# over levels 2-5 on the placed gear bodies). Re-analysing them must give the recorded verdicts:
#   chen2021:      level 2 certified (largest GCI 0.710 %), level 3 0.430 % (at the STP middle, whose
#                  L5/4/3 order is 0.82): fem.level = 3 gets the note that the coarser level 2 is
#                  certified too;
#   chen2021_c025: level 2 certified (0.843 %), level 3 0.609 %.
# The day a study or the GCI analysis moves, this fails until the record follows. Also checks the
# warning for a level the study does not certify (a study of levels 3-5 only, judged at level 2)
# and that each sentinel's theta is where study_sentinels puts it (re-analysis rejects a row
# 1e-9 rad off).
set -euo pipefail
gearval=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
analyse() {  # analyse CASE_FILE STUDY NAME: re-analyse a shipped study, stdout to $work/NAME.log
  "$gearval" fem "$1" --convergence --from-solutions "$2" --out "$work/$3" > "$work/$3.log" 2> "$work/$3.err"
}
expect() {  # expect FILE TEXT
  grep -qF "$2" "$1" || { echo "missing in $1: $2"; cat "$1"; exit 1; }
}

study=$src/reports/results/chen2021/convergence_solutions.csv
analyse "$src/cases/chen2021.toml" "$study" chen2021
expect "$work/chen2021.log" "Coarsest level with GCI <= 1 % at every sentinel: 2 (fem.level = 3)"
expect "$work/chen2021.log" "level 2: largest GCI over 8 of 8 sentinels = 0.710 %"
expect "$work/chen2021.log" "level 3: largest GCI over 8 of 8 sentinels = 0.430 %"
expect "$work/chen2021.log" "stp_middle L5/4/3: k = 1.52713e+08 / 1.52810e+08 / 1.52938e+08 N/m, p = 0.82"
expect "$work/chen2021.err" "note: fem.level = 3 is certified, and so is the coarser level 2"
if grep -q "warning" "$work/chen2021.err"; then cat "$work/chen2021.err"; exit 1; fi
echo "chen2021: level 2 certified (0.710 %), level 3 0.430 %"

study=$src/reports/results/chen2021_c025/convergence_solutions.csv
analyse "$src/cases/chen2021_c025.toml" "$study" c025
expect "$work/c025.log" "Coarsest level with GCI <= 1 % at every sentinel: 2 (fem.level = 3)"
expect "$work/c025.log" "level 2: largest GCI over 8 of 8 sentinels = 0.843 %"
expect "$work/c025.log" "level 3: largest GCI over 8 of 8 sentinels = 0.609 %"
expect "$work/c025.err" "note: fem.level = 3 is certified, and so is the coarser level 2"
echo "chen2021_c025: level 2 certified (0.843 %), level 3 0.609 %"

# A level the study cannot judge (coarser than its levels) is flagged: chen2021's levels 3-5 only,
# with fem.level = 2.
head -1 "$src/reports/results/chen2021/convergence_solutions.csv" > "$work/l345.csv"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "level") c = i } NR > 1 && $c >= 3' \
  "$src/reports/results/chen2021/convergence_solutions.csv" >> "$work/l345.csv"
{ cat "$src/cases/chen2021.toml"; printf '\n[fem]\nlevel = 2\nconvergence_levels = [3, 4, 5]\n'; } > "$work/l345.toml"
analyse "$work/l345.toml" "$work/l345.csv" l345
expect "$work/l345.err" "warning: this study gives no GCI at every sentinel for fem.level = 2: set fem.level = 3"
echo "default level certified OK"
