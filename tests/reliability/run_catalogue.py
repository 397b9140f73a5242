#!/usr/bin/python3
"""Runs catalogue.txt: every bad input gets its exit code and a one-line error naming the problem.

Usage: run_catalogue.py GEARVAL SOURCE_DIR WORK_DIR
"""
import os
import re
import shutil
import subprocess
import sys

gearval, src, work = sys.argv[1:4]
here = os.path.join(src, "tests", "reliability")
base = open(os.path.join(src, "cases", "chen2021.toml")).read()


def edited(edit_text):
    """The Table 1 case with an edit file applied (see catalogue.txt)."""
    if edit_text.startswith("#raw"):
        return edit_text.split("\n", 1)[1] if "\n" in edit_text else ""
    lines = base.split("\n")
    section, touched = None, set()
    for raw in edit_text.splitlines():
        line = raw.strip()
        if not line:
            continue
        if line.startswith("["):
            section = line
            if section not in lines:
                lines += ["", section]
            continue
        start = lines.index(section) + 1
        end = next((i for i in range(start, len(lines)) if lines[i].startswith("[")), len(lines))
        key = line.lstrip("-").split("=")[0].strip()
        at = next((i for i in range(start, end) if re.match(re.escape(key) + r"\s*=", lines[i])), None)
        if line.startswith("-"):
            if at is None:
                raise SystemExit(f"edit drops {key}, which {section} does not have")
            del lines[at]
        elif at is not None and (section, key) not in touched:
            lines[at] = line
        else:
            while end > start and lines[end - 1] == "":
                end -= 1
            lines.insert(end, line)
        touched.add((section, key))
    return "\n".join(lines)


shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures, n = [], 0
for row in open(os.path.join(here, "catalogue.txt")):
    if not row.strip() or row.startswith("#"):
        continue
    name, args, code, fragment = [f.strip() for f in row.split(" | ")]
    n += 1
    case = os.path.join(work, f"{name}.toml")
    edit = os.path.join(here, "edits", f"{name}.toml")
    with open(case, "w") as f:
        f.write(edited(open(edit).read()) if os.path.exists(edit) else base)
    out = os.path.join(work, f"{name}.out")
    os.makedirs(out)
    argv = [gearval] + [a.replace("CASE", case).replace("OUT", out).replace("SRC", src) for a in args.split()]
    try:
        p = subprocess.run(argv, capture_output=True, text=True, timeout=120)
    except subprocess.TimeoutExpired:
        failures.append(f"{name}: hung (killed after 120 s)")
        continue
    errors = [l for l in p.stderr.splitlines() if "error" in l or "tool failed" in l or "ERROR" in l]
    problem = None
    if p.returncode != int(code):
        problem = f"exit {p.returncode}, expected {code}"
    elif fragment not in p.stderr:
        problem = f"stderr lacks {fragment!r}"
    elif int(code) == 2 and len(errors) != 1:
        problem = f"{len(errors)} error lines, expected one"
    elif int(code) == 2 and len(errors[0]) > 1000:
        problem = f"the error line is {len(errors[0])} characters long"
    if problem:
        failures.append(f"{name}: {problem}\n    {args}\n    stderr: {p.stderr.strip()[:400]}")
    else:
        print(f"ok {name}: exit {code}: {errors[0][:150] if errors else p.stderr.strip()[:150]}")
for f in failures:
    print("FAIL", f)
print(f"{n - len(failures)} of {n} bad inputs answered as the catalogue says")
sys.exit(1 if failures else 0)
