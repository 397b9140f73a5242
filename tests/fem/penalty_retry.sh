#!/usr/bin/env bash
# The x10-penalty retry on "too many cutbacks", with a ccx that fails the first run of a position
# (the real ccx everywhere else):
# - torque control (node-to-surface): the retry's solve is the result, with penalty_Pa_per_m x10
#   and the warning "retried with penalty x10";
# - rotation control (surface-to-surface, the default) from the bracketing pass alone: as under
#   torque control, the retry is the solve;
# - rotation control with fem.centred_pass: only the bracketing pass failed and was retried; k
#   comes from the centred pass at the case's penalty, so there is no warning and the penalty
#   column is the case's.
set -euo pipefail
gearval=$1 src=$2 work=$3 py=${4:-python3}
rm -rf "$work" && mkdir -p "$work"
ccx=$(command -v ccx)
fake=$work/ccx_cutbacks_once
cat > "$fake" <<SH
#!/bin/sh
case "\$PWD" in */retry_penalty_x10|*/rotation_pass_*) exec $ccx "\$@" ;; esac
[ "\$1" = "-v" ] && exec $ccx -v
echo " *ERROR: too many cutbacks"
exit 0
SH
chmod +x "$fake"
n2s=$work/c025_n2s.toml
{ cat "$src/cases/chen2021_c025.toml"; printf '\n[fem]\ncontact = "node_to_surface"\n'; } > "$n2s"
fem() { "$gearval" fem "$1" --contact-solver ccx --theta 0.1 --level 0 --cycles 0 --out "$2" > "$2.log" 2>&1 || { cat "$2.log"; exit 1; }; }
col() { awk -F, -v name="$2" 'NR==1{for(i=1;i<=NF;i++) if ($i==name) c=i} NR==2{print $c}' "$1"; }

fem "$n2s" "$work/plain"
GEARVAL_CCX=$fake fem "$n2s" "$work/n2s"
GEARVAL_CCX=$fake fem "$src/cases/chen2021_c025.toml" "$work/s2s_single"
centred=$work/c025_centred.toml
{ cat "$src/cases/chen2021_c025.toml"; printf '\n[fem]\ncentred_pass = true\n'; } > "$centred"
GEARVAL_CCX=$fake fem "$centred" "$work/s2s"
K=$(col "$work/plain/tvms_fem.csv" penalty_Pa_per_m)

# Torque control, and rotation control from the bracketing pass alone: the retry is the solve.
for run in n2s s2s_single; do
  grep -q "warning: first solve failed (.*too many cutbacks.*); retried with penalty x10" "$work/$run.log" ||
    { echo "$run: no retry warning"; cat "$work/$run.log"; exit 1; }
  "$py" -c "import sys; a, b = map(float, sys.argv[1:]); sys.exit(abs(a / b - 10) > 1e-9)" \
    "$(col "$work/$run/tvms_fem.csv" penalty_Pa_per_m)" "$K" || { echo "$run: penalty not x10"; exit 1; }
  [[ $(col "$work/$run/tvms_fem.csv" checks) == ok ]]
done
[[ ! -e $work/s2s_single/work/N0_L0_p00/rotation_pass_2 ]] || { echo "s2s_single: a centred pass ran"; exit 1; }

# Rotation control: the bracketing pass was retried, the centred pass was not.
[[ -f $work/s2s/work/N0_L0_p00/retry_penalty_x10/job.dat ]] || { echo "rotation control: no retry ran"; exit 1; }
[[ -f $work/s2s/work/N0_L0_p00/rotation_pass_2/job.dat ]] || { echo "rotation control: no centred pass"; exit 1; }
if grep -q "retried with penalty x10" "$work/s2s.log"; then
  echo "rotation control: a bracketing pass's retry reported for the centred pass's k"; cat "$work/s2s.log"; exit 1
fi
[[ $(col "$work/s2s/tvms_fem.csv" penalty_Pa_per_m) == "$K" ]] || { echo "rotation control: penalty not the case's"; exit 1; }
[[ $(col "$work/s2s/tvms_fem.csv" checks) == ok ]]
echo "penalty retry: torque control and the single rotation pass report it (K x10); with the centred pass the bracketing-pass retry does not reach k"
