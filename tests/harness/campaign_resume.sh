#!/usr/bin/env bash
# Requirement: kill -9 during a campaign and resume gives results byte-identical to an
# uninterrupted run, and no finished solve is repeated; a crashing ccx fails only its own job
# (exit 3, reason and log reported) and --retry-failed reruns only that job.
# Usage: campaign_resume.sh GEARVAL SOURCE_DIR WORK_DIR
set -euo pipefail
gearval=$1 src=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
small=(--theta 0.1,0.3 --level 0 --cycles 0 --no-convergence -j 2)
case=$src/cases/chen2021.toml
# Exit 1 is the gate's verdict on this deliberately tiny campaign (one wear state, two positions):
# these tests are about the jobs, so accept it; 2, 3 and 4 are failures.
campaign() { local rc=0; "$gearval" campaign "$@" || rc=$?; [ "$rc" -le 1 ] || return "$rc"; }

echo "== uninterrupted run"
campaign "$case" --out "$work/a" "${small[@]}" > "$work/a.log" 2>&1
total=$("$gearval" campaign "$case" --out "$work/dry" "${small[@]}" --dry-run | tail -n 1 | awk '{print $1}')
# The summary's gate column is the gate's own verdict word (FAIL and INCONCLUSIVE both exit 1).
word=$(grep -o '^Gate [A-Z]*' "$work/a/chen2021/logs/gate.log" | awk '{print $2}')
grep -Eq "^chen2021 .* $word\$" "$work/a.log" ||
  { echo "FAIL: campaign summary does not show the gate verdict '$word'"; tail -n 5 "$work/a.log"; exit 1; }
# ... and the FE mesh verdict: here the sweep level and that no GCI study ran (--no-convergence).
grep -q "^chen2021: FE sweeps at L0; no convergence study$" "$work/a.log" ||
  { echo "FAIL: campaign summary lacks the FE mesh line"; tail -n 5 "$work/a.log"; exit 1; }

echo "== run killed with SIGKILL after the first finished job, then resumed"
"$gearval" campaign "$case" --out "$work/b" "${small[@]}" > "$work/b1.log" 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  n=$( (find "$work/b/cache" -maxdepth 1 -mindepth 1 -type d 2>/dev/null || true) | wc -l)
  [ "$n" -ge 2 ] && break
  sleep 0.2
done
# SIGKILL the campaign process itself (found by its command line, not by $!); its job processes
# die with it (PR_SET_PDEATHSIG), as after a real crash: wait until they are gone.
for p in $(pgrep -f "campaign $case --out $work/b " || true); do kill -9 "$p" 2>/dev/null || true; done
wait "$pid" 2>/dev/null || true
for _ in $(seq 1 300); do pgrep -f "$work/b/cases" >/dev/null || break; sleep 0.2; done
finished=$(find "$work/b/cache" -maxdepth 1 -mindepth 1 -type d | wc -l)
echo "killed with $finished of $total jobs finished"
campaign "$case" --out "$work/b" "${small[@]}" > "$work/b2.log" 2>&1
rerun=$(grep -c '^campaign: done' "$work/b2.log" || true)
cached=$(grep -c '^campaign: cached' "$work/b2.log" || true)
echo "resume ran $rerun jobs and reused $cached"
[ "$cached" -eq "$finished" ] || { echo "FAIL: expected $finished cached jobs"; exit 1; }
[ $((rerun + cached)) -eq "$total" ] || { echo "FAIL: jobs do not add up to $total"; exit 1; }
for f in chen2021/tvms_fem.csv chen2021/wear_summary.csv; do
  cmp "$work/a/$f" "$work/b/$f" || { echo "FAIL: $f differs after resume"; exit 1; }
done

echo "== a ccx that segfaults on its first call"
real_ccx=$(command -v ccx)
cat > "$work/fake_ccx" <<FAKE
#!/bin/sh
# -v answers like the real ccx so the tool version (part of the cache key) is unchanged.
if [ "\$1" = "-v" ]; then exec "$real_ccx" -v; fi
if mkdir "$work/fake_ccx.crashed" 2>/dev/null; then echo "fake ccx: crashing"; kill -SEGV \$\$; fi
exec "$real_ccx" "\$@"
FAKE
chmod +x "$work/fake_ccx"
set +e
GEARVAL_CCX="$work/fake_ccx" "$gearval" campaign "$case" --out "$work/c" "${small[@]}" > "$work/c.log" 2>&1
rc=$?
set -e
echo "exit code $rc"
[ "$rc" -eq 3 ] || { echo "FAIL: expected exit code 3"; cat "$work/c.log"; exit 1; }
nfail=$(grep -c '^campaign: FAILED' "$work/c.log" || true)
[ "$nfail" -eq 1 ] || { echo "FAIL: expected exactly one failed job, got $nfail"; exit 1; }
grep '^campaign: FAILED' "$work/c.log"
grep -q 'log:' "$work/c.log"
/usr/bin/python3 - "$work/c/chen2021/failed_jobs.json" "$work/c" <<'PY'
import json, os, sys
failed = json.load(open(sys.argv[1]))
assert len(failed) == 1, failed
# The record names the failed job's kept files and log relative to the campaign directory.
for k in ("kept", "log"):
    assert not os.path.isabs(failed[0][k]) and os.path.exists(os.path.join(sys.argv[2], failed[0][k])), (k, failed[0])
assert os.path.isfile(os.path.join(sys.argv[2], failed[0]["kept"], "job.log")), failed[0]
print("failed_jobs.json:", failed[0]["label"], "-", failed[0]["reason"][:80], "- kept in", failed[0]["kept"])
PY
grep -q 'FAIL .*campaign job(s) feeding this check failed' "$work/c/chen2021/logs/gate.log" ||
  { echo "FAIL: the gate did not mark the checks of the failed wear state"; exit 1; }
GEARVAL_CCX="$work/fake_ccx" campaign "$case" --out "$work/c" "${small[@]}" --retry-failed > "$work/c2.log" 2>&1
[ "$(grep -c '^campaign: done' "$work/c2.log")" -eq 1 ] || { echo "FAIL: --retry-failed should rerun exactly one job"; exit 1; }
cmp "$work/a/chen2021/tvms_fem.csv" "$work/c/chen2021/tvms_fem.csv"
echo "== a convergence study whose solves fail keeps what it wrote"
cat > "$work/crash_ccx" <<FAKE
#!/bin/sh
if [ "\$1" = "-v" ]; then exec "$real_ccx" -v; fi
echo "fake ccx: crashing"; kill -SEGV \$\$
FAKE
chmod +x "$work/crash_ccx"
set +e
# Levels 0-2 only: the meshes of levels 3 and 4 would take minutes before ccx is even called.
{ cat "$case"; printf '\n[fem]\nconvergence_levels = [0, 1, 2]\n'; } > "$work/study.toml"
GEARVAL_CCX="$work/crash_ccx" "$gearval" campaign "$work/study.toml" --out "$work/d" --theta 0.1 --level 0 --cycles 0 \
  -j 2 > "$work/d.log" 2>&1
rc=$?
set -e
[ "$rc" -eq 3 ] || { echo "FAIL: expected exit code 3, got $rc"; tail -n 5 "$work/d.log"; exit 1; }
/usr/bin/python3 - "$work/d/chen2021" <<'PY'
import json, os, sys
d = sys.argv[1]
study = [f for f in json.load(open(os.path.join(d, "failed_jobs.json"))) if f["kind"] == "convergence"]
assert len(study) == 1, study
kept = study[0]["partial_outputs"]
assert "convergence_solutions.csv" in kept, kept
for f in kept:
    assert os.path.isfile(os.path.join(d, f)), f
print("failed study kept:", ", ".join(kept))
PY
grep -q "^chen2021: FE sweeps at L0.*study" "$work/d.log" && grep -Eq "study (incomplete|failed)" "$work/d.log" ||
  { echo "FAIL: the summary does not say the study failed"; tail -n 5 "$work/d.log"; exit 1; }
echo "campaign resume and fault tolerance: OK"
