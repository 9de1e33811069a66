#!/usr/bin/python3
"""Malformed inputs for `winglbm check` and `winglbm run`, generated from the shipped
inputs/*.toml: every key deleted, retyped (string, array, table, bool, huge integer, negative,
0, NaN, inf), duplicated and misspelt; files truncated, replaced by binary garbage, given a
non-UTF-8 byte, emptied, replaced by a directory, given an unknown section; `--set` without
`=`, with an unknown key, with a value of the wrong type.

Every malformed case must end, for both commands, with exit status 2 and a message naming
the key or the file (for a value out of range, the allowed range too), within 5 s, without a
signal or a sanitizer report, and without writing a file. Some mutations can leave a valid
input (a deleted key with a default, a 0 where 0 means "off", a truncation at a line's end):
those may also pass `check` (exit 0), and are then not run.

    fuzz_inputs.py WINGLBM INPUTS_DIR [--fast] [--list] [--jobs N] [--timeout S]

--fast runs a fixed subset (the first case of each class and one in 20 of the rest: 49 of
520); the whole set is for jobs/fuzz_sanitizers.sh."""

import argparse
import concurrent.futures
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import tomllib

TIMEOUT_S = 5.0
HUGE = "1" + "0" * 30  # beyond a TOML (64-bit) integer
SANITIZER = re.compile(r"ERROR: AddressSanitizer|runtime error:|ERROR: LeakSanitizer|"
                       r"SUMMARY: (Address|UndefinedBehavior)Sanitizer")
RANGE = re.compile(r"must be (a|an) .*(>|<|in [\[(])|must be one of|must be .*\[")


class Case:
    def __init__(self, name, text=None, sets=(), must_fail=True, names=(), range_expected=False,
                 kind="file", cls=None):
        self.name = name          # unique, for the report
        self.cls = cls or name.split(":")[0]
        self.text = text          # bytes of the input file (None: see kind)
        self.sets = list(sets)    # --set arguments
        self.must_fail = must_fail
        self.names = list(names)  # the message must contain one of these (the file is added)
        self.range_expected = range_expected
        self.kind = kind          # file, directory, missing


def kind_of(value):
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, (int, float)):
        return "number"
    if isinstance(value, str):
        return "string"
    if isinstance(value, list):
        return "array"
    return "table"


def key_lines(text):
    """(section, key, line index) of every `key = value` line of a TOML text."""
    section, out = "", []
    for i, line in enumerate(text.splitlines()):
        s = line.strip()
        m = re.match(r"\[([A-Za-z0-9_]+)\]", s)
        if m:
            section = m.group(1)
            continue
        m = re.match(r"([A-Za-z0-9_]+)\s*=", s)
        if m and section:
            out.append((section, m.group(1), i))
    return out


def replace_line(text, index, new_line):
    lines = text.splitlines()
    if new_line is None:
        del lines[index]
    else:
        lines[index] = new_line
    return "\n".join(lines) + "\n"


def generate(inputs_dir):
    files = sorted(p for p in pathlib.Path(inputs_dir).glob("*.toml"))
    cases, seen = [], set()
    retypes = [("string", '"not a number"'), ("array", "[1, 2]"), ("table", "{ a = 1 }"),
               ("bool", "true"), ("huge", HUGE), ("negative", "-1"), ("zero", "0"),
               ("nan", "nan"), ("inf", "inf")]
    for path in files:
        text = path.read_text()
        data = tomllib.loads(text)
        for section, key, i in key_lines(text):
            dotted = f"{section}.{key}"
            if dotted in seen:  # each key once, from the first file that has it
                continue
            seen.add(dotted)
            original = data[section][key]
            kind = kind_of(original)
            line = text.splitlines()[i]
            cases.append(Case(f"delete:{dotted}", replace_line(text, i, None).encode(),
                              must_fail=False, names=[dotted]))
            for label, value in retypes:
                same_kind = {"string": kind == "string", "array": kind == "array",
                             "bool": kind == "bool", "negative": kind == "number",
                             "zero": kind == "number"}.get(label, False)
                cases.append(Case(f"retype_{label}:{dotted}",
                                  replace_line(text, i, f"{key} = {value}").encode(),
                                  must_fail=not same_kind, names=[dotted],
                                  range_expected=kind == "number" and label in
                                  ("negative", "zero", "nan", "inf"),
                                  cls=f"retype_{label}"))
            cases.append(Case(f"duplicate:{dotted}",
                              replace_line(text, i, line + "\n" + line).encode(),
                              names=[dotted, key]))
            misspelt = key[:-1] + ("x" if key[-1] != "x" else "y")
            cases.append(Case(f"misspell:{dotted}",
                              replace_line(text, i, line.replace(key, misspelt, 1)).encode(),
                              names=[f"{section}.{misspelt}"]))
        raw = text.encode()
        stem = path.stem
        for fraction in (0.3, 0.71):
            cut = int(len(raw) * fraction)
            # What is left may be refused by a check across keys, which names its keys.
            cases.append(Case(f"truncate_{fraction}:{stem}", raw[:cut], must_fail=False,
                              names=[f"{s}.{k}" for s, k, _ in key_lines(text)], cls="truncate"))
        garbage = bytes((i * 151 + 7 * len(stem)) % 256 for i in range(400))
        cases.append(Case(f"garbage:{stem}", garbage))
        name_line = next(i for s, k, i in key_lines(text) if s == "case" and k == "name")
        lines = [ln.encode() for ln in text.splitlines()]
        lines[name_line] = lines[name_line].replace(b'"', b'"\xff', 1)
        cases.append(Case(f"non_utf8_string:{stem}", b"\n".join(lines) + b"\n",
                          names=["case.name"], cls="non_utf8"))
        cases.append(Case(f"non_utf8_comment:{stem}", b"# \xfe\xff comment\n" + raw,
                          cls="non_utf8"))
        cases.append(Case(f"unknown_section:{stem}", raw + b"\n[turbulence]\nmodel = \"les\"\n",
                          names=["turbulence"]))
        cases.append(Case(f"unknown_key_in_section:{stem}", raw.replace(
            b"[flow]\n", b"[flow]\nviscosity = 0.1\n", 1), names=["flow.viscosity"],
            cls="misspell"))
    base = files[0].read_bytes()
    cases.append(Case("empty:", b""))
    cases.append(Case("whitespace_only:", b"\n\n   \n", cls="empty"))
    cases.append(Case("directory:", kind="directory"))
    cases.append(Case("missing_file:", kind="missing"))
    for s, names in (("flow.Re", ["flow.Re"]), ("flow.Re=", ["flow.Re"]),
                     ("=100", ["=100"]), ("Re=100", ["Re"]), ("flow.Reynolds=100", ["flow.Reynolds"]),
                     ("turbulence.model=1", ["turbulence"]), ("flow.Re=\"fast\"", ["flow.Re"]),
                     ("flow.Re=[1,2]", ["flow.Re"]), ("grid.L_cells=12.5", ["grid.L_cells"]),
                     ("grid.L_cells=true", ["grid.L_cells"]), ("case.model=3", ["case.model"]),
                     ("case.model=\"helicopter\"", ["case.model"]),
                     ("time.periods=-1", ["time.periods"]), ("time.periods=nan", ["time.periods"]),
                     (f"grid.L_cells={HUGE}", ["grid.L_cells"]),
                     ("parallel.ranks=[1,1]", ["parallel.ranks"]),
                     ("output.dir=", ["output.dir"]), ("ib.body_points=1", ["ib.body_points"]),
                     ("flow.Re=1e400", ["flow.Re"]), ("flow.Re=100 # c", []),
                     ("flow..Re=1", ["flow..Re"]), ("flow.Re.x=1", ["flow.Re"])):
        must = s != "flow.Re=100 # c"
        cases.append(Case(f"set:{s}", base, sets=[s], must_fail=must, names=names,
                          range_expected=s in ("time.periods=-1",), cls="set"))
    return cases


def run_case(binary, case, command, workdir, timeout=TIMEOUT_S):
    """(ok, what) for one command of one case; runs in an empty folder, which must stay so."""
    tmp = pathlib.Path(tempfile.mkdtemp(dir=workdir))
    run_dir = tmp / "cwd"
    run_dir.mkdir()
    if case.kind == "directory":
        target = tmp / "input.toml"
        target.mkdir()
    elif case.kind == "missing":
        target = tmp / "no_such_input.toml"
    else:
        target = tmp / "input.toml"
        target.write_bytes(case.text)
    args = [binary, command, str(target)] + [a for s in case.sets for a in ("--set", s)]
    start = time.monotonic()
    try:
        proc = subprocess.run(args, cwd=run_dir, capture_output=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        shutil.rmtree(tmp, ignore_errors=True)
        return False, f"no exit within {timeout} s (hang)", None
    seconds = time.monotonic() - start
    out = (proc.stdout + proc.stderr).decode("utf-8", "replace")
    written = sorted(str(p.relative_to(run_dir)) for p in run_dir.rglob("*"))
    shutil.rmtree(tmp, ignore_errors=True)
    problems = []
    if proc.returncode < 0:
        problems.append(f"killed by signal {-proc.returncode}")
    if SANITIZER.search(out):
        problems.append("sanitizer report")
    if written:
        problems.append(f"wrote {written}")
    status = proc.returncode
    if status == 2:
        names = case.names + [str(target)]
        if not any(n in out for n in names):
            problems.append(f"the message names none of {names}")
        if case.range_expected and "must be" in out and not RANGE.search(out):
            problems.append("a value out of range without the allowed range")
    elif status != 0 or case.must_fail:
        problems.append(f"exit status {status}, expected 2")
    what = "; ".join(problems) if problems else f"exit {status} in {seconds:.2f} s"
    if problems:
        what += "\n    output: " + out.strip().replace("\n", "\n            ")[:1200]
    return not problems, what, status


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("binary")
    p.add_argument("inputs")
    p.add_argument("--fast", action="store_true", help="the ctest subset")
    p.add_argument("--list", action="store_true", help="list the cases only")
    p.add_argument("--jobs", type=int, default=1, help="cases run at once (default 1)")
    p.add_argument("--timeout", type=float, default=TIMEOUT_S,
                   help=f"seconds per command (default {TIMEOUT_S}; more under sanitizers)")
    a = p.parse_args()
    a.binary = os.path.abspath(a.binary)
    cases = generate(a.inputs)
    if a.fast:  # the first case of every class, and one in 20 of the rest
        first = {}
        for k, c in enumerate(cases):
            first.setdefault(c.name.split(":")[0], k)
        cases = [c for k, c in enumerate(cases) if k % 20 == 0 or k in first.values()]
    if a.list:
        for c in cases:
            print(c.name, "(must fail)" if c.must_fail else "(may pass check)")
        return 0
    env_note = os.environ.get("ASAN_OPTIONS", "")
    print(f"{len(cases)} cases{' under ASAN_OPTIONS=' + env_note if env_note else ''}")
    failures, counts = [], {}

    alone = threading.Lock()
    retried = []

    def checked(case, name):
        # A timeout on a loaded machine is tried once more with nothing else running: a real
        # hang hangs again.
        result = run_case(a.binary, case, name, workdir, a.timeout)
        if result[2] is None:
            with alone:
                retried.append(f"{case.name} [{name}]")
                result = run_case(a.binary, case, name, workdir, a.timeout)
        return result

    def one(case):
        with alone:  # held only while a retry runs
            pass
        ok, what, status = checked(case, "check")
        results = [("check", ok, what)]
        if ok and status == 2:  # run must refuse the same input before allocating
            results.append(("run",) + checked(case, "run")[:2])
        return case, status, results

    with tempfile.TemporaryDirectory() as workdir:
        # Each command spends most of its time waiting for MPI's start-up: --jobs overlaps them.
        with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
            for case, status, results in pool.map(one, cases):
                c = counts.setdefault(case.cls, {"cases": 0, "refused": 0, "valid": 0, "failed": 0})
                c["cases"] += 1
                good = all(r[1] for r in results)
                c["failed" if not good else ("refused" if status == 2 else "valid")] += 1
                for command, ok, what in results:
                    if not ok:
                        failures.append(f"{case.name} [{command}]: {what}")
    print(f"{'class':24} {'cases':>6} {'refused':>8} {'valid':>6} {'failed':>7}")
    for cls, c in sorted(counts.items()):
        print(f"{cls:24} {c['cases']:>6} {c['refused']:>8} {c['valid']:>6} {c['failed']:>7}")
    total = sum(c["cases"] for c in counts.values())
    print(f"{'all':24} {total:>6} {sum(c['refused'] for c in counts.values()):>8} "
          f"{sum(c['valid'] for c in counts.values()):>6} {len(failures):>7}")
    for r in retried:
        print("retried after a timeout:", r)
    for f in failures:
        print("FAIL", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
