#!/usr/bin/env python3
"""The bad-input corpus (tests/bad-input/manifest.tsv): every file is a
mistake a user makes. For each case, mien must exit 2, print nothing on
stdout, print exactly the expected `FILE:LINE:COL: error: ...` lines on
stderr (the first one containing the text that says what to change), not
crash (no signal, no sanitizer report: either would break the line format),
keep each line short (under 1000 characters) and write no output file (every {out} lies in a fresh empty folder, which
must still be empty afterwards: no OUT, no OUT.partial).

The 10 MB attribute and the deeply nested elements are generated here, in a
temporary folder, not committed. Cases run in parallel, from the corpus
folder, so the file names in the diagnostics are the manifest's.
Prints one line per case and 'N passed, N failed'; exits 1 on any failure."""
import argparse
import concurrent.futures
import os
import re
import shlex
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))

# name -> bytes of the generated files (generated/NAME in the manifest).
TEN_MB = 10 * 1024 * 1024
GENERATED = {
    # A level of ten million digits: too large to be finite, and the message
    # quotes a short piece of it, not all of it.
    "huge-attribute.xml": b'<MOVEMENT channel="emotion" time="0" duration="1" masseter="1' + b"0" * TEN_MB + b'"/>\n',
    # A 10 MB attribute name: unknown, and the "did you mean" search must not
    # compare it character by character with every name.
    "huge-attribute-name.xml": b'<MOVEMENT channel="emotion" time="0" duration="1" ' + b"a" * TEN_MB + b'="1"/>\n',
    # 100,000 elements inside each other, closed properly.
    "deep-nesting.xml": b'<MOVEMENT channel="emotion" time="0" duration="1">' * 100_000 + b"</MOVEMENT>" * 100_000 + b"\n",
    # 100,000 opening tags that are never closed.
    "deep-unclosed.xml": b"<HEAD>" * 100_000 + b"\n",
}


def read_manifest(path):
    cases = []
    with open(path, encoding="utf-8") as f:
        for number, raw in enumerate(f, 1):
            line = raw.rstrip("\n")
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            fields = line.split("\t")
            if len(fields) != 4:
                raise SystemExit(f"{path}:{number}: expected FILE<TAB>COMMAND<TAB>AT<TAB>SAYS, got {line!r}")
            file, command, at, says = fields
            cases.append({"line": number, "file": file, "command": command, "at": at.split(), "says": says})
    return cases


def run_case(case, mien, gen_dir, tmp_root, timeout):
    file = case["file"]
    if file.startswith("generated/"):
        file = os.path.join(gen_dir, file[len("generated/"):])
    out_dir = tempfile.mkdtemp(dir=tmp_root)
    out = os.path.join(out_dir, "out")
    args = [a.replace("{file}", file).replace("{out}", out) for a in shlex.split(case["command"])]
    problems = []
    try:
        r = subprocess.run(mien + args, cwd=HERE, capture_output=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return [f"no answer within {timeout} s"]
    err = r.stderr.decode("utf-8", errors="replace")
    if r.returncode < 0:
        problems.append(f"killed by signal {-r.returncode}")
    elif r.returncode != 2:
        problems.append(f"exit status {r.returncode}, not 2")
    if r.stdout:
        problems.append(f"{len(r.stdout)} bytes on stdout: {r.stdout[:120]!r}")
    left = os.listdir(out_dir)
    if left:
        problems.append(f"wrote {left} although the input is bad")
    lines = err.splitlines()
    if len(lines) != len(case["at"]):
        problems.append(f"{len(lines)} lines on stderr, expected {len(case['at'])}")
    pattern = re.compile(re.escape(file) + r":(\d+)(?::(\d+))?: error: (.+)")
    for i, (got, want) in enumerate(zip(lines, case["at"])):
        if len(got) > 1000:  # a 10 MB value is quoted in part, not whole
            problems.append(f"stderr line {i + 1} is {len(got)} characters long")
        m = pattern.fullmatch(got)
        if m is None:
            problems.append(f"stderr line {i + 1} is not '{file}:LINE:COL: error: ...'")
            continue
        want_line, _, want_col = want.partition(":")
        if m.group(1) != want_line or (want_col and m.group(2) != want_col):
            problems.append(f"diagnostic {i + 1} at {m.group(1)}:{m.group(2)}, expected {want}")
        if i == 0 and case["says"] not in m.group(3):
            problems.append(f"the message does not say {case['says']!r}")
    if problems:
        problems.append("stderr: " + err[:600].replace("\n", "\n        "))
    return problems


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mien", required=True)
    ap.add_argument("--manifest", default=os.path.join(HERE, "manifest.tsv"))
    ap.add_argument("--emulator", default="")
    # The cases are short processes that mostly wait (start-up, loading);
    # twice the cores keeps both busy.
    ap.add_argument("--jobs", type=int, default=2 * (os.cpu_count() or 2))
    ap.add_argument("--timeout", type=float, default=60)
    args = ap.parse_args()
    mien = shlex.split(args.emulator.replace(";", " ")) + [os.path.abspath(args.mien)]
    cases = read_manifest(args.manifest)
    missing = [c for c in cases if not c["file"].startswith("generated/") and not os.path.exists(os.path.join(HERE, c["file"]))]
    for c in missing:
        print(f"FAIL  {c['file']}: listed in the manifest (line {c['line']}) but not in the corpus")
    listed = {c["file"] for c in cases}
    generated = {"generated/" + name for name in GENERATED}
    for name in sorted(generated - listed):
        print(f"FAIL  {name}: generated but not in the manifest")
    failed = len(missing) + len(generated - listed)
    with tempfile.TemporaryDirectory(prefix="mien-bad-input-") as tmp:
        gen_dir = os.path.join(tmp, "generated")
        os.mkdir(gen_dir)
        for name, data in GENERATED.items():
            with open(os.path.join(gen_dir, name), "wb") as f:
                f.write(data)
        runnable = [c for c in cases if c not in missing]
        # The generated (large) cases first, so none is left running alone at the end.
        order = sorted(runnable, key=lambda c: not c["file"].startswith("generated/"))
        with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
            futures = {id(c): pool.submit(run_case, c, mien, gen_dir, tmp, args.timeout) for c in order}
            for case in runnable:
                future = futures[id(case)]
                problems = future.result()
                if problems:
                    failed += 1
                    print(f"FAIL  {case['file']} ({case['command']}): " + "\n      ".join(problems))
                else:
                    print(f"ok    {case['file']}")
    print(f"{len(cases) - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
