#!/usr/bin/env python3
"""`mien compile` and `mien frames FILE.cue` through the CLI: every example
compiles, its cue's frames equal the script's (csv and hash, byte for byte);
bad cues and bad scripts follow the bad-input contract (exit 2, one error line
naming the file, nothing on stdout, no output file)."""
import os
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
import mien_cli  # noqa: E402


def main():
    a = mien_cli.arguments("examples")
    mien = mien_cli.Mien(a)
    check = mien_cli.Checks(verbose=False)
    tmp = tempfile.mkdtemp(prefix="mien-cue-cli-")
    # Two examples, one with speech: the gtest round trip (tests/firmware/target/cue/cue_test.cpp)
    # covers every example in-process; this checks the commands themselves.
    examples = ["demo.xml", "paper-figure7.xml"]
    for name in examples:
        script = os.path.join(a.examples, name)
        cue = os.path.join(tmp, name + ".cue")
        r = mien("compile", script, "-o", cue)
        check(f"compile {name}", r.returncode == 0 and r.stdout == b"", f"{r.returncode} {r.stderr[-300:]!r}")
        check(f"{name}: no partial left", not os.path.exists(cue + ".partial"))
        for fmt in ("csv", "hash"):
            want = mien("frames", script, "--format", fmt)
            got = mien("frames", cue, "--format", fmt)
            check(f"frames {name}.cue --format {fmt}", got.returncode == 0, f"exit {got.returncode} {got.stderr!r}")
            check(f"{name}: {fmt} of the cue equals the script's", got.stdout == want.stdout and len(want.stdout) > 0)

    # --verbose anywhere on the line: the same frames; notes (FILE: note: ...,
    # e.g. generated movements dropped) are all it adds, on stderr.
    script = os.path.join(a.examples, examples[0])
    plain = mien("frames", script, "--format", "hash")
    for args in (("--verbose", "frames", script, "--format", "hash"), ("frames", script, "--verbose", "--format", "hash")):
        r = mien(*args)
        extra = [line for line in r.stderr.decode().splitlines() if line not in plain.stderr.decode().splitlines()]
        check(f"{' '.join(args[:2])}: --verbose accepted, frames unchanged", r.returncode == 0 and r.stdout == plain.stdout,
              f"{r.returncode} {r.stderr[-200:]!r}")
        check("--verbose adds only note lines", all(": note: " in line and line.startswith(script) for line in extra), repr(extra))

    good = mien_cli.read_bytes(os.path.join(tmp, examples[0] + ".cue"))
    bad_cues = {
        "truncated": good[: len(good) // 2],
        "header-only": good[:64],
        "flipped": good[:100] + bytes([good[100] ^ 0x10]) + good[101:],
        "trailing": good + b"\0",
        "version": good[:4] + b"\x07\x00" + good[6:],
        "magic-only": b"MCUE",
    }
    for label, data in bad_cues.items():
        path = mien_cli.write(os.path.join(tmp, label + ".cue"), data)
        fmt = "csv" if label in ("truncated", "flipped") else "hash"
        ok, detail = mien_cli.bad_input(mien("frames", path, "--format", fmt), path, 1, 1, r"^cue: ", count=1)
        check(f"bad cue {label}: exit 2, one line at 1:1, nothing on stdout", ok, detail)

    bad_script = mien_cli.write(os.path.join(tmp, "bad.xml"), "<emotion type=\"nope\">x</emotion>\n")
    out = os.path.join(tmp, "bad.cue")
    ok, detail = mien_cli.bad_input(mien("compile", bad_script, "-o", out), bad_script)
    check("compile bad script: exit 2 naming the file, no output", ok and mien_cli.no_output(out), detail)
    # Plays on the host (whose engine looks 1023 ticks ahead) but not on a
    # board (63): bad input for compile, not an internal error (fuzz_markup,
    # tests/fuzz/regressions/markup/dmin-beyond-a-boards-lookahead.xml).
    far = mien_cli.write(os.path.join(tmp, "far.xml"), '<CONFIG tick_hz="50" dmin_offset="5.4"/>\n'
                         '<MOVEMENT channel="emotion" time="0" duration="3" masseter="0.2"/>\n')
    check("far.xml plays on the host", mien("frames", far, "--format", "hash").returncode == 0, "")
    out = os.path.join(tmp, "far.cue")
    ok, detail = mien_cli.bad_input(mien("compile", far, "-o", out), far, 1, 1, r"^cue: .*dmin_offset", count=1)
    check("compile beyond a board's lookahead: exit 2, one line naming dmin_offset, no output",
          ok and mien_cli.no_output(out), detail)
    r = mien("compile", os.path.join(a.examples, examples[0]), "-o", os.path.join(tmp, "no-such-dir", "x.cue"))
    check("compile to an unwritable place: exit 1", r.returncode == 1 and r.stdout == b"", r.returncode)

    # A cue compiles again to the same bytes (a cue is read wherever a script is).
    again = os.path.join(tmp, "again.cue")
    r = mien("compile", os.path.join(tmp, examples[0] + ".cue"), "-o", again)
    check("cue -> cue is the identity", r.returncode == 0 and mien_cli.read_bytes(again) == good)

    return check.report()


if __name__ == "__main__":
    sys.exit(main())
