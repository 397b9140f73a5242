#!/usr/bin/env bash
# Requirement: a campaign's results do not depend on where it ran. The same tiny campaign run in
# two directories at different depths gives byte-identical case trees (cost records *_timing.csv
# and stage logs aside), and no result file names the directory it was written in.
# Usage: campaign_relocatable.sh GEARVAL SOURCE_DIR WORK_DIR
set -euo pipefail
gearval=$1 src=$2 work=$3
rm -rf "$work"; mkdir -p "$work/a" "$work/b/one/two"
run() { local rc=0; "$gearval" campaign "$src/cases/chen2021.toml" --out "$1" --theta 0.1,0.3 --level 0 --cycles 0 \
          --no-convergence -j 2 > "$1.log" 2>&1 || rc=$?; [ "$rc" -le 1 ] || { tail -n 5 "$1.log"; exit 1; }; }
run "$work/a/x"
run "$work/b/one/two/y"
a=$work/a/x/chen2021 b=$work/b/one/two/y/chen2021
list() { (cd "$1" && find . -type f ! -name '*_timing.csv' ! -path './logs/*' | LC_ALL=C sort); }
diff <(list "$a") <(list "$b") || { echo "FAIL: the two case trees hold different files"; exit 1; }
n=0
while read -r f; do
  cmp -s "$a/$f" "$b/$f" || { echo "FAIL: $f differs between the two directories"; exit 1; }
  n=$((n + 1))
done < <(list "$a")
if grep -rlF "$work" "$a" "$b" --exclude='*_timing.csv' --exclude-dir=logs; then
  echo "FAIL: result files above name the directory they were written in"; exit 1
fi
[ "$n" -ge 10 ] || { echo "FAIL: only $n files compared"; exit 1; }
echo "campaign relocatable: $n files byte-identical in both directories"
