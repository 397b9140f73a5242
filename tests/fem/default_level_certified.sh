#!/usr/bin/env bash
# The default FE level is a measured choice, checked against the shipped convergence studies
# (eight sentinels each; the defaults' studies in reports/results/<case>/, the earlier ones beside
# them). The verdicts are recorded: this test fails (to be updated) the
# day a study or the GCI analysis moves.
#   chen2021 (model 0.9.0: penalty factor 100, k from the bracketing pass; study/ says how it was
#   made: levels 0-3 in one run, level 4 solved apart and appended, 40 of 40) certifies level 3
#   (0.842 %), the default since session 12, not level 1 (1.539 %, the load-extended sentinel
#   before P) nor level 2 (1.054 %, the DTP middle): no warning and no note;
#   chen2021_c025 (model 0.10.0, session 14: levels 0-4 in one run, 40 of 40) certifies level 1
#   (0.950 %, the STP middle), so the default level 3 (0.342 %) gets the note that a coarser one is
#   certified.
# History, surface-to-surface at penalty factor 10 (<case>/penalty10_study/, model 0.8.0): level 1
#   certified for chen2021 (0.855 %; but factor 10 was ~0.5 % soft at the sentinel before P at
#   every level) and chen2021_c025 (0.692 %; level 4 at six sentinels, 38 of 40).
# History, node-to-surface contact (n2s_study/, model 0.7.0, 40 of 40 each):
#   chen2021_c025 certifies level 1 (0.982 %, before P) and level 2 (0.326 %);
#   chen2021 certifies no level: the load-extended sentinel before P (the wheel tip corner on the
#   pinion flank) changes by -0.18 / -0.17 % per level at L2-L4, so p is forced to 0.5 (1.98 % at
#   L1, 1.59 % at L2); the other seven are <= 0.88 % at L1 and <= 0.41 % at L2;
#   the model 0.5.0 study with a 0.25 mm tip edge round (tip_round_025/, six sentinels) certifies
#   no level.
# Also checks the warning for an uncertified level and the note for a finer one. The rows' theta
# must be where study_sentinels puts each sentinel (re-analysis rejects a row 1e-9 rad off), so
# this also checks that the two DTP-side near-switch sentinels sit on the sweep's positions.
set -euo pipefail
gearval=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
analyse() {  # analyse CASE_FILE STUDY NAME: re-analyse a shipped study, stdout to $work/NAME.log
  "$gearval" fem "$1" --convergence --from-solutions "$2" --out "$work/$3" > "$work/$3.log" 2> "$work/$3.err"
}
no_warning() {  # no_warning NAME: the analysis NAME neither warned nor noted
  if grep -q "warning\|note" "$work/$1.err"; then cat "$work/$1.err"; exit 1; fi
}
expect() {  # expect FILE TEXT
  grep -qF "$2" "$1" || { echo "missing in $1: $2"; cat "$1"; exit 1; }
}

ccx_penalty_case() {  # ccx_penalty_case CASE NAME: the case with ccx's penalty contact on the sharp tooth (the studies up to session 17)
  local f=$work/$2.toml
  { cat "$src/cases/$1.toml"; printf '\n[fem]\ncontact_solver = "ccx"\nconvergence_levels = [0, 1, 2, 3, 4]\n'
    printf '[mesh]\ntip_edge_radius_mm = 0\n'; } > "$f"
  echo "$f"
}
ccx_case=$(ccx_penalty_case chen2021 chen2021_ccx) ccx_c025=$(ccx_penalty_case chen2021_c025 c025_ccx)

n2s() {  # n2s CASE NAME [LINES...]: the case with node-to-surface contact (the history studies)
  local f=$work/$2.toml
  { cat "$src/cases/$1.toml"; printf '\n[fem]\ncontact = "node_to_surface"\npenalty_factor = 10\n'; shift 2; printf '%s\n' "$@"; } > "$f"
  echo "$f"
}

# The defaults since session 18 (condensed contact, mortar rows, 0.05 mm tip edge round, levels 2-5;
# reports/results/<case>/convergence_solutions.csv): chen2021 certifies level 3 (0.960 %, at theta = 0
# where the order sits at its floor of 0.5 and the L4 -> L5 change is the larger; level 2: 1.368 %).
study=$src/reports/results/chen2021/convergence_solutions.csv
analyse "$src/cases/chen2021.toml" "$study" default
expect "$work/default.log" "Coarsest level with GCI <= 1 % at every sentinel: 3 (fem.level = 3)"
expect "$work/default.log" "level 2: largest GCI over 8 of 8 sentinels = 1.368 %"
expect "$work/default.log" "level 3: largest GCI over 8 of 8 sentinels = 0.960 %"
expect "$work/default.log" "switch_stp_to_dtp L5/4/3: k = 2.31175e+08 / 2.31447e+08 / 2.31501e+08 N/m, p = 0.50"
expect "$work/default.log" "extended_dtp_before_switch L5/4/3: k = 2.16643e+08 / 2.16734e+08 / 2.17107e+08 N/m, p = 4.13"
no_warning default
echo "chen2021, the defaults: level 3 certified (0.960 %; level 2 1.368 %)"
# chen2021_c025 with the defaults: level 3 certified (0.655 %, the load-extended sentinel before P);
# level 2 1.032 % (session 17's mesh, only the contact teeth's rounds refined: 0.764 %).
study=$src/reports/results/chen2021_c025/convergence_solutions.csv
analyse "$src/cases/chen2021_c025.toml" "$study" default_c025
expect "$work/default_c025.log" "Coarsest level with GCI <= 1 % at every sentinel: 3 (fem.level = 3)"
expect "$work/default_c025.log" "level 2: largest GCI over 8 of 8 sentinels = 1.032 %"
expect "$work/default_c025.log" "level 3: largest GCI over 8 of 8 sentinels = 0.655 %"
expect "$work/default_c025.log" "extended_dtp_before_switch L5/4/3: k = 2.46838e+08 / 2.47037e+08 / 2.47280e+08 N/m, p = 0.61"
no_warning default_c025
echo "chen2021_c025, the defaults: level 3 certified (0.655 %; level 2 1.032 %)"

# The ccx penalty-contact study on the sharp tooth (the default up to session 17, now in ccx_penalty/).
study=$src/reports/results/chen2021/ccx_penalty/convergence_solutions.csv
analyse "$ccx_case" "$study" chen2021
expect "$work/chen2021.log" "Coarsest level with GCI <= 1 % at every sentinel: 3 (fem.level = 3)"
expect "$work/chen2021.log" "level 1: largest GCI over 8 of 8 sentinels = 1.539 %"
expect "$work/chen2021.log" "level 2: largest GCI over 8 of 8 sentinels = 1.054 %"
expect "$work/chen2021.log" "level 3: largest GCI over 8 of 8 sentinels = 0.842 %"
expect "$work/chen2021.log" "level 4: largest GCI over 8 of 8 sentinels = 0.672 %"
expect "$work/chen2021.log" "extended_dtp_before_switch L4/3/2: k = 2.19793e+08 / 2.19957e+08 / 2.20152e+08 N/m, p = 0.51"
no_warning chen2021
echo "chen2021: recorded verdict holds (the default level 3 certified, 0.842 %; level 1 is not, 1.539 %)"

study=$src/reports/results/chen2021/penalty10_study/convergence_solutions.csv
analyse "$src/cases/chen2021.toml" "$study" chen2021_f10
expect "$work/chen2021_f10.log" "Coarsest level with GCI <= 1 % at every sentinel: 1 (fem.level = 3)"
expect "$work/chen2021_f10.log" "level 1: largest GCI over 8 of 8 sentinels = 0.855 %"
expect "$work/chen2021_f10.log" "level 2: largest GCI over 8 of 8 sentinels = 0.398 %"
expect "$work/chen2021_f10.log" "level 4: largest GCI over 8 of 8 sentinels = 0.124 %"
expect "$work/chen2021_f10.log" "extended_dtp_before_switch L4/3/2: k = 2.18803e+08 / 2.18848e+08 / 2.18983e+08 N/m, p = 3.21"
expect "$work/chen2021_f10.err" "note: fem.level = 3 is certified, and so is the coarser level 1"
echo "chen2021, penalty factor 10 (model 0.8.0): level 1 certified (0.855 %)"

study=$src/reports/results/chen2021_c025/ccx_penalty/convergence_solutions.csv
analyse "$ccx_c025" "$study" c025
expect "$work/c025.log" "Coarsest level with GCI <= 1 % at every sentinel: 1 (fem.level = 3)"
expect "$work/c025.log" "level 1: largest GCI over 8 of 8 sentinels = 0.950 %"
expect "$work/c025.log" "level 2: largest GCI over 8 of 8 sentinels = 0.555 %"
expect "$work/c025.log" "level 3: largest GCI over 8 of 8 sentinels = 0.342 %"
expect "$work/c025.log" "level 4: largest GCI over 8 of 8 sentinels = 0.209 %"
expect "$work/c025.err" "note: fem.level = 3 is certified, and so is the coarser level 1"
echo "chen2021_c025 (model 0.10.0 study): level 1 certified (0.950 %), so the default level 3 is too (0.342 %)"

study=$src/reports/results/chen2021_c025/penalty10_study/convergence_solutions.csv
analyse "$src/cases/chen2021_c025.toml" "$study" c025_f10
expect "$work/c025_f10.log" "Coarsest level with GCI <= 1 % at every sentinel: 1 (fem.level = 3)"
expect "$work/c025_f10.log" "level 1: largest GCI over 8 of 8 sentinels = 0.692 %"
expect "$work/c025_f10.log" "level 2: largest GCI over 8 of 8 sentinels = 0.294 %"
expect "$work/c025_f10.log" "level 4: largest GCI over 6 of 8 sentinels = 0.083 %"
echo "chen2021_c025, penalty factor 10 (model 0.8.0): level 1 certified (0.692 %)"

# History: the node-to-surface studies (model 0.7.0).
study=$src/reports/results/chen2021_c025/n2s_study/convergence_solutions.csv
analyse "$(n2s chen2021_c025 c025_n2s)" "$study" c025_n2s
expect "$work/c025_n2s.log" "Coarsest level with GCI <= 1 % at every sentinel: 1 (fem.level = 3)"
expect "$work/c025_n2s.log" "level 1: largest GCI over 8 of 8 sentinels = 0.982 %"
expect "$work/c025_n2s.log" "level 2: largest GCI over 8 of 8 sentinels = 0.326 %"
echo "chen2021_c025, node-to-surface: level 1 certified (0.982 %), level 2 too (0.326 %)"

study=$src/reports/results/chen2021/n2s_study/convergence_solutions.csv
analyse "$(n2s chen2021 chen2021_n2s)" "$study" chen2021_n2s
expect "$work/chen2021_n2s.log" "No level reached GCI <= 1 % at every sentinel"
expect "$work/chen2021_n2s.log" "level 1: largest GCI over 8 of 8 sentinels = 1.979 %"
expect "$work/chen2021_n2s.log" "level 2: largest GCI over 8 of 8 sentinels = 1.588 %"
expect "$work/chen2021_n2s.err" "warning: fem.level = 3 is not certified by this study"
grep -v extended_dtp_before_switch "$study" > "$work/chen2021_seven.csv"
analyse "$work/chen2021_n2s.toml" "$work/chen2021_seven.csv" chen2021_seven
expect "$work/chen2021_seven.log" "level 1: largest GCI over 7 of 8 sentinels = 0.876 %"
expect "$work/chen2021_seven.log" "level 2: largest GCI over 7 of 8 sentinels = 0.409 %"
echo "chen2021, node-to-surface: recorded verdict holds (no level; 1.98 % at L1 before P, the other seven <= 0.88 %)"

# The same pair with a 0.25 mm tip edge round (model 0.5.0, tip_round_025/, node-to-surface): still
# no level; the load-extended sentinel after theta_d keeps every level above 1 %, the other five are
# <= 0.854 % at level 2 (that study predates the two DTP-side sentinels, so it can certify no level anyway).
study=$src/reports/results/chen2021_c025/tip_round_025/convergence_solutions.csv
round=$(n2s chen2021_c025 round '[mesh]' 'tip_edge_radius_mm = 0.25')
"$gearval" fem "$round" --convergence --from-solutions "$study" --out "$work/round" \
  > "$work/round.log" 2>&1
grep -q "No level reached GCI <= 1 % at every sentinel" "$work/round.log" || { cat "$work/round.log"; exit 1; }
grep -q "level 2: largest GCI over 6 of 8 sentinels = 2.053 %" "$work/round.log" || { cat "$work/round.log"; exit 1; }
grep -v extended_dtp_after_switch "$study" > "$work/round_five.csv"
"$gearval" fem "$round" --convergence --from-solutions "$work/round_five.csv" --out "$work/round5" \
  > "$work/round5.log" 2>&1
grep -q "level 2: largest GCI over 5 of 8 sentinels = 0.854 %" "$work/round5.log" || { cat "$work/round5.log"; exit 1; }
echo "chen2021_c025, tip round 0.25 mm: recorded verdict holds (no level; 2.05 % at L2 after theta_d)"

# The condensed contact solver (fem.contact_solver = "condensed", not the default; its studies are in
# reports/results/chen2021/condensed_study/). Session 16's finite sliding with 7 deg corners, levels
# 2-5: no level certified, because the wheel's tip corner before P drifts by ~0.3 % per level (1.715 %
# at L3; every other sentinel <= 0.375 %). Session 15's small sliding with 10 deg corners: levels 2-5
# certify level 3 (0.992 %, the lip at theta = 0), levels 0-4 certify none (1.549 % at L3).
cond=$src/reports/results/chen2021/condensed_study
analyse "$src/cases/chen2021.toml" "$cond/finite7_levels2-5/convergence_solutions.csv" cond_finite7
expect "$work/cond_finite7.log" "No level reached GCI <= 1 % at every sentinel"
expect "$work/cond_finite7.log" "level 3: largest GCI over 8 of 8 sentinels = 1.715 %"
expect "$work/cond_finite7.log" "level 5: largest GCI over 8 of 8 sentinels = 1.040 %"
expect "$work/cond_finite7.log" "extended_dtp_before_switch L5/4/3: k = 2.18599e+08 / 2.19124e+08 / 2.19797e+08 N/m, p = 0.74"
grep -v extended_dtp_before_switch "$cond/finite7_levels2-5/convergence_solutions.csv" > "$work/cond_finite7_seven.csv"
analyse "$src/cases/chen2021.toml" "$work/cond_finite7_seven.csv" cond_finite7_seven
expect "$work/cond_finite7_seven.log" "level 3: largest GCI over 7 of 8 sentinels = 0.375 %"
echo "chen2021, condensed (finite sliding, 7 deg): no level certified (L3 1.715 % before P; the other seven <= 0.375 %)"
analyse "$src/cases/chen2021.toml" "$cond/levels2-5/convergence_solutions.csv" cond_small10
expect "$work/cond_small10.log" "Coarsest level with GCI <= 1 % at every sentinel: 3 (fem.level = 3)"
expect "$work/cond_small10.log" "level 3: largest GCI over 8 of 8 sentinels = 0.992 %"
analyse "$src/cases/chen2021.toml" "$cond/levels0-4/convergence_solutions.csv" cond_small10_04
expect "$work/cond_small10_04.log" "No level reached GCI <= 1 % at every sentinel"
expect "$work/cond_small10_04.log" "level 3: largest GCI over 8 of 8 sentinels = 1.549 %"
echo "chen2021, condensed (small sliding, 10 deg): levels 2-5 certify level 3 (0.992 %), levels 0-4 none (1.549 %)"

# Session 17: condensed with mortar rows and a 0.05 mm tip edge round (only the contact teeth's rounds
# at the corner size, before session 18's mesher change): levels 2-5 certify level 3 (0.959 %, at theta = 0 where
# the 5/4/3 order sits at its floor), the tip-corner sentinel before P no longer limits (p = 0.5 too, 0.72 %).
mr=$work/mortar_round.toml
{ cat "$src/cases/chen2021.toml"
  printf '\n[fem]\ncontact_solver = "condensed"\ncondensed_constraints = "mortar"\nconvergence_levels = [2, 3, 4, 5]\n'
  printf '\n[mesh]\ntip_edge_radius_mm = 0.05\n'; } > "$mr"
analyse "$mr" "$cond/mortar_round005_levels2-5/convergence_solutions.csv" cond_mortar_round
expect "$work/cond_mortar_round.log" "Coarsest level with GCI <= 1 % at every sentinel: 3 (fem.level = 3)"
expect "$work/cond_mortar_round.log" "level 2: largest GCI over 8 of 8 sentinels = 1.382 %"
expect "$work/cond_mortar_round.log" "level 3: largest GCI over 8 of 8 sentinels = 0.959 %"
expect "$work/cond_mortar_round.log" "switch_stp_to_dtp L5/4/3: k = 2.31172e+08 / 2.31450e+08 / 2.31464e+08 N/m, p = 0.50"
expect "$work/cond_mortar_round.log" "extended_dtp_before_switch L5/4/3: k = 2.16600e+08 / 2.16778e+08 / 2.16887e+08 N/m, p = 0.50"
echo "chen2021, condensed + mortar + 0.05 mm tip round: level 3 certified (0.959 %)"
# chen2021_c025 in the same campaign: level 2 certified (0.764 %), level 3 0.481 % (after theta_d, p = 0.73).
mr25=$work/mortar_round_c025.toml
{ cat "$src/cases/chen2021_c025.toml"
  printf '\n[fem]\ncontact_solver = "condensed"\ncondensed_constraints = "mortar"\nconvergence_levels = [2, 3, 4, 5]\n'
  printf '\n[mesh]\ntip_edge_radius_mm = 0.05\n'; } > "$mr25"
analyse "$mr25" "$src/reports/results/chen2021_c025/condensed_study/mortar_round005_campaign/convergence_solutions.csv" \
  cond_mortar_round_c025
expect "$work/cond_mortar_round_c025.log" "Coarsest level with GCI <= 1 % at every sentinel: 2 (fem.level = 3)"
expect "$work/cond_mortar_round_c025.log" "level 2: largest GCI over 8 of 8 sentinels = 0.764 %"
expect "$work/cond_mortar_round_c025.log" "level 3: largest GCI over 8 of 8 sentinels = 0.481 %"
echo "chen2021_c025, condensed + mortar + 0.05 mm tip round: level 2 certified (0.764 %), level 3 0.481 %"

# A level below the certified one is flagged with the level to use; a finer one gets a note.
study=$src/reports/results/chen2021_c025/ccx_penalty/convergence_solutions.csv
for lv in 0 3; do
  { cat "$src/cases/chen2021_c025.toml"; printf '\n[fem]\ncontact_solver = "ccx"\nconvergence_levels = [0, 1, 2, 3, 4]\nlevel = %s\n' "$lv"
    printf '[mesh]\ntip_edge_radius_mm = 0\n'; } > "$work/L$lv.toml"
  analyse "$work/L$lv.toml" "$study" "L$lv"
done
expect "$work/L0.err" "warning: fem.level = 0 is not certified by this study (GCI > 1 % at a sentinel): set fem.level = 1"
expect "$work/L3.err" "note: fem.level = 3 is certified, and so is the coarser level 1"
echo "default level certified OK"
