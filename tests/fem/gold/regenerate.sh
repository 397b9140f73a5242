#!/bin/sh
# Regenerates the FE regression candidate and, only with --approve, makes it the gold file.
#
#   tests/fem/gold/regenerate.sh condensed|per_position|ccx [--approve]
#   (GEARVAL=path/to/gearval, default build/harness/gearval)
#
# condensed (the default fem.contact_solver, with its defaults: gear bodies condensed once and
# placed) -> chen2021_c025_L0_condensed.csv; per_position (the same solver on a mesh per position,
# fem.mesh_per_position = true, the cross-check) -> chen2021_c025_L0_condensed_per_position.csv;
# ccx (penalty contact in ccx, on per-position meshes) -> chen2021_c025_L0.csv.
# Without --approve: solves the regression positions into tests/fem/gold/candidate/ (not committed)
# and prints old vs new k per position. Review that table (and candidate/tvms_fem.csv: checks must
# be "ok"), then rerun with --approve to copy the candidate over the gold file and commit it with a
# message saying why the values changed.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
gearval=${GEARVAL:-$root/build/harness/gearval}
solver=${1:-}
case $solver in
  condensed) gold=$here/chen2021_c025_L0_condensed.csv; args="--contact-solver condensed" ;;
  per_position) gold=$here/chen2021_c025_L0_condensed_per_position.csv
    args="--contact-solver condensed --mesh-per-position true" ;;
  ccx) gold=$here/chen2021_c025_L0.csv; args="--contact-solver ccx" ;;
  *) echo "usage: $0 condensed|per_position|ccx [--approve]" >&2; exit 2 ;;
esac
shift
cand=$here/candidate/$solver
# Keep these in sync with tests/fem/test_fem_regression.cpp.
thetas=0,0.10805,0.21611,0.30440,0.38485
level=0
if [ "${1:-}" = "--approve" ]; then
  [ -f "$cand/tvms_fem.csv" ] || { echo "no candidate: run without --approve first" >&2; exit 2; }
  cp "$cand/tvms_fem.csv" "$gold"
  echo "approved: $gold (commit it with the reason for the change)"
  exit 0
fi
rm -rf "$cand"
"$gearval" fem "$root/cases/chen2021_c025.toml" $args --out "$cand" --theta "$thetas" \
  --level "$level" -j 1
if [ -f "$gold" ]; then
  python3 - "$gold" "$cand/tvms_fem.csv" <<'PY'
import csv, sys
old = {r["theta_rad"]: r for r in csv.DictReader(open(sys.argv[1]))}
for r in csv.DictReader(open(sys.argv[2])):
    o = old.get(r["theta_rad"])
    if o is None:
        print(f"theta {r['theta_rad']}: new position"); continue
    for k in ("k_N_per_m", "k_tangent_N_per_m"):
        a, b = float(o[k]), float(r[k])
        print(f"theta {float(r['theta_rad']):.5f} {k}: gold {a:.6e} new {b:.6e} ({100*(b-a)/a:+.4f} %)")
    print(f"   zone_fe gold {o['zone_fe']} new {r['zone_fe']}, checks: {r['checks']}")
PY
fi
echo "review the table above, then: $0 $solver --approve"
