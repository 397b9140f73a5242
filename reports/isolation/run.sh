#!/bin/sh
# Isolation runs for the Table 2 comparison: one modelling change per run, FE and
# compare at the same four positions of the main sweep's 24-position grid (two DTP, two STP),
# healthy gears. Each run writes DIR/isolation/<name>/ (tvms_fem.csv + a `gearval compare` output),
# which `gearval report DIR` tabulates.
#
#   reports/isolation/run.sh DIR [JOBS]      (GEARVAL=path/to/gearval, default build/harness/gearval)
#
#   fe_generated_same_positions  cases/chen2021.toml as shipped (rack-generated tooth, plane stress)
#   fe_idealised_geometry        FE on the analytical model's App. B tooth     (geometry idealisation)
#   fe_plane_strain              FE in plane strain                            (plane stress vs strain)
#   tip_clearance_025            analytical and FE both with c* = 0.25         (tip-clearance reading)
set -eu
here=$(cd "$(dirname "$0")/../.." && pwd)
dir=${1:?usage: run.sh DIR [JOBS]}
jobs=${2:-2}
gearval=${GEARVAL:-$here/build/harness/gearval}
# i P / 20 for i = 3, 7, 13, 17 (P = 2 pi / 16): grid points of fem::period_positions(pair, 24).
thetas=0.058904862254808621,0.13744467859455345,0.25525440310417069,0.33379421944391552
run() {  # NAME CASE
  out=$dir/isolation/$1
  rm -rf "$out"
  "$gearval" fem "$2" --out "$out" --theta "$thetas" --cycles 0 -j "$jobs" > "$out.fem.log" 2>&1 ||
    { echo "run.sh: gearval fem failed for $1 (log: $out.fem.log)" >&2; exit 3; }
  "$gearval" compare "$2" --out "$out" > "$out.compare.log" 2>&1 ||
    { echo "run.sh: gearval compare failed for $1 (log: $out.compare.log)" >&2; exit 3; }
  rm -rf "$out/work" "$out/tvms_fem_timing.csv"
  echo "run.sh: $1 done"
}
mkdir -p "$dir/isolation"
run fe_generated_same_positions "$here/cases/chen2021.toml"
run fe_idealised_geometry "$here/reports/isolation/chen2021_idealised.toml"
run fe_plane_strain "$here/reports/isolation/chen2021_plane_strain.toml"
run tip_clearance_025 "$here/cases/chen2021_c025.toml"
