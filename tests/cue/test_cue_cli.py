#!/usr/bin/env python3
"""`mien compile` and `mien frames FILE.cue` through the CLI: every example
compiles, its cue's frames equal the script's (csv and hash, byte for byte);
bad cues and bad scripts follow the bad-input contract (exit 2, one error line
naming the file, nothing on stdout, no output file)."""
import argparse
import os
import shlex
import subprocess
import sys
import tempfile

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


PREFIX = []  # the cross build's emulator (qemu-aarch64 ...), if any


def run(mien, *args):
    return subprocess.run([*PREFIX, mien, *args], capture_output=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mien", required=True)
    ap.add_argument("--examples", required=True)
    ap.add_argument("--emulator", default="")
    a = ap.parse_args()
    PREFIX.extend(shlex.split(a.emulator.replace(";", " ")))
    tmp = tempfile.mkdtemp(prefix="mien-cue-cli-")
    # Two examples, one with speech: the gtest round trip (tests/cue/cue_test.cpp)
    # covers every example in-process; this checks the commands themselves.
    examples = ["demo.xml", "paper-figure7.xml"]
    for name in examples:
        script = os.path.join(a.examples, name)
        cue = os.path.join(tmp, name + ".cue")
        r = run(a.mien, "compile", script, "-o", cue)
        check(r.returncode == 0 and r.stdout == b"", f"compile {name}: {r.returncode} {r.stderr[-300:]!r}")
        check(not os.path.exists(cue + ".partial"), f"{name}: no partial left")
        for fmt in ("csv", "hash"):
            want = run(a.mien, "frames", script, "--format", fmt)
            got = run(a.mien, "frames", cue, "--format", fmt)
            check(got.returncode == 0, f"frames {name}.cue --format {fmt}: exit {got.returncode} {got.stderr!r}")
            check(got.stdout == want.stdout and len(want.stdout) > 0, f"{name}: {fmt} of the cue differs from the script's")

    good = open(os.path.join(tmp, examples[0] + ".cue"), "rb").read()
    bad_cues = {
        "truncated": good[: len(good) // 2],
        "header-only": good[:64],
        "flipped": good[:100] + bytes([good[100] ^ 0x10]) + good[101:],
        "trailing": good + b"\0",
        "version": good[:4] + b"\x07\x00" + good[6:],
        "magic-only": b"MCUE",
    }
    for label, data in bad_cues.items():
        path = os.path.join(tmp, label + ".cue")
        open(path, "wb").write(data)
        fmt = "csv" if label in ("truncated", "flipped") else "hash"
        r = run(a.mien, "frames", path, "--format", fmt)
        lines = r.stderr.decode().splitlines()
        check(r.returncode == 2, f"bad cue {label}: exit {r.returncode}")
        check(r.stdout == b"", f"bad cue {label}: stdout empty")
        check(len(lines) == 1 and lines[0].startswith(path + ":1:1: error: cue: "), f"bad cue {label}: one line, got {lines}")

    bad_script = os.path.join(tmp, "bad.xml")
    open(bad_script, "w").write("<emotion type=\"nope\">x</emotion>\n")
    out = os.path.join(tmp, "bad.cue")
    r = run(a.mien, "compile", bad_script, "-o", out)
    check(r.returncode == 2 and r.stdout == b"" and not os.path.exists(out), f"compile bad script: {r.returncode}")
    check(r.stderr.decode().startswith(bad_script + ":"), f"compile bad script names the file: {r.stderr!r}")
    # Plays on the host (whose engine looks 1023 ticks ahead) but not on a
    # board (63): bad input for compile, not an internal error (fuzz_markup,
    # tests/fuzz/regressions/markup/dmin-beyond-a-boards-lookahead.xml).
    far = os.path.join(tmp, "far.xml")
    open(far, "w").write('<CONFIG tick_hz="50" dmin_offset="5.4"/>\n'
                         '<MOVEMENT channel="emotion" time="0" duration="3" masseter="0.2"/>\n')
    check(run(a.mien, "frames", far, "--format", "hash").returncode == 0, "far.xml plays on the host")
    out = os.path.join(tmp, "far.cue")
    r = run(a.mien, "compile", far, "-o", out)
    lines = r.stderr.decode().splitlines()
    check(r.returncode == 2 and r.stdout == b"" and not os.path.exists(out), f"compile beyond a board's lookahead: {r.returncode}")
    check(len(lines) == 1 and lines[0].startswith(far + ":1:1: error: cue: ") and "dmin_offset" in lines[0],
          f"compile beyond a board's lookahead: one line naming dmin_offset, got {lines}")
    r = run(a.mien, "compile", os.path.join(a.examples, examples[0]), "-o", os.path.join(tmp, "no-such-dir", "x.cue"))
    check(r.returncode == 1 and r.stdout == b"", f"compile to an unwritable place: exit {r.returncode}")

    # A cue compiles again to the same bytes (a cue is read wherever a script is).
    again = os.path.join(tmp, "again.cue")
    r = run(a.mien, "compile", os.path.join(tmp, examples[0] + ".cue"), "-o", again)
    check(r.returncode == 0 and open(again, "rb").read() == good, "cue -> cue is the identity")

    print(f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
