#!/bin/bash
# gearval fem's command-line overrides (--contact-solver, --penalty-factor) must show in
# case_resolved.toml: it is the record of what ran. No solve needed (GEARVAL_CCX=/bin/true).
set -u
gearval=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
GEARVAL_CCX=/bin/true "$gearval" fem "$src/cases/chen2021_c025.toml" --contact-solver condensed --penalty-factor 30 \
  --theta 0.1 --level 0 --out "$work/o" > "$work/log" 2>&1
f="$work/o/case_resolved.toml"
fail=0
grep -qx 'contact_solver = "condensed"' "$f" || { echo "FAIL: contact_solver override not in $f"; fail=1; }
grep -qx 'penalty_factor = 30.0' "$f" || { echo "FAIL: penalty_factor override not in $f"; fail=1; }
"$gearval" fem "$src/cases/chen2021_c025.toml" --contact-solver nonsense --theta 0.1 --out "$work/bad" > "$work/bad.log" 2>&1
rc=$?
[ "$rc" -eq 2 ] || { echo "FAIL: --contact-solver nonsense exited $rc, want 2"; fail=1; }
[ $fail -eq 0 ] && echo "overrides_resolved: OK"
exit $fail
