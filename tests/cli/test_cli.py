#!/usr/bin/env python3
"""End-to-end tests of the `mien` CLI: the output contract and every class of
bad input (exit 2, `FILE:LINE:COL: error: ...` on stderr, nothing on stdout).
Prints 'N passed, N failed' and exits non-zero on any failure."""
import argparse
import os
import re
import shlex
import subprocess
import sys
import tempfile

NAMES = ("zygomatic_major_l zygomatic_major_r zygomatic_minor_l zygomatic_minor_r triangularis_l triangularis_r "
         "risorius_l risorius_r depressor_labii_l depressor_labii_r mentalis_l mentalis_r orbicularis_oris_funneler "
         "orbicularis_oris_pressor frontalis_medialis_l frontalis_medialis_r frontalis_lateralis_l "
         "frontalis_lateralis_r levator_labii_nasi_l levator_labii_nasi_r levator_labii_superioris_l "
         "levator_labii_superioris_r depressor_supercilii_l depressor_supercilii_r corrugator_supercilii_l "
         "corrugator_supercilii_r depressor_glabellae_l depressor_glabellae_r levator_palpebrae_superioris_l "
         "levator_palpebrae_superioris_r orbicularis_oculi_palpebralis_l orbicularis_oculi_palpebralis_r "
         "orbicularis_oculi_orbitalis_l orbicularis_oculi_orbitalis_r masseter eye_yaw eye_pitch head_pitch "
         "head_yaw head_roll").split()

M = '<MOVEMENT channel="emotion" time="0" duration="2" onset="0.5" offset="0.5" '

# name, script bytes, expected (line, col) of the first error, regex of its message
BAD = [
    ("malformed", M + 'masseter="0.5"\n<MOVEMENT channel="emotion" time="3"', 2, None, r"malformed markup"),
    ("unclosed-quote", M + 'masseter="0.5/>\n', 1, None, r"malformed markup"),
    ("unknown-tag", '<SMILE time="0"/>\n', 1, 1, r"unknown tag <SMILE>"),
    ("unknown-attribute", M + 'speed="3"/>\n', 1, 76, r"unknown MOVEMENT attribute or parameter 'speed'"),
    ("unknown-parameter", M + 'zygomatic_majr="0.5"/>\n', 1, 76, r"zygomatic_majr.*did you mean 'zygomatic_major"),
    ("unknown-config", '<CONFIG tick_rate="100"/>\n', 1, 9, r"unknown CONFIG attribute 'tick_rate'"),
    ("non-numeric", M + 'masseter="lots"/>\n', 1, 76, r"must be a finite number, not 'lots'"),
    ("nan", M + 'masseter="nan"/>\n', 1, 76, r"finite number"),
    ("inf-time", '<MOVEMENT channel="emotion" time="inf" duration="2" masseter="0.5"/>\n', 1, 29, r"finite number"),
    ("out-of-range", M + 'masseter="1.5"/>\n', 1, 76, r"out of range.*\[0, 1\]"),
    ("signed-out-of-range", M + 'head_yaw="-1.2"/>\n', 1, 76, r"out of range.*\[-1, 1\]"),
    ("negative-duration", '<MOVEMENT channel="emotion" time="0" duration="-2" masseter="0.5"/>\n', 1, 38,
     r"duration must not be negative"),
    ("zero-duration", '<MOVEMENT channel="emotion" time="0" duration="0" masseter="0.5"/>\n', 1, 38,
     r"greater than 0"),
    ("onset-offset-too-long", '<MOVEMENT channel="emotion" time="0" duration="1" onset="0.7" offset="0.5" '
     'masseter="0.5"/>\n', 1, 1, r"onset \+ offset .* longer than the duration"),
    ("nested", M + 'masseter="0.5"/>\n<MOVEMENT channel="emotion" time="0.5" duration="1" masseter="0.2"/>\n', 2, 1,
     r"nested inside the emotion movement at line 1"),
    ("same-start", M + 'masseter="0.5"/>\n<MOVEMENT channel="emotion" time="0" duration="3" masseter="0.2"/>\n', 2, 1,
     r"same tick"),
    ("capacity", "".join('<MOVEMENT channel="emotion" time="%.2f" duration="%.2f" onset="0" offset="0" masseter="0.5"/>\n'
                         % (0.02 * i, 2 + 0.02 * i) for i in range(8)), 6, 1, r"too many emotion movements at once"),
    ("unknown-channel", '<MOVEMENT channel="lips" time="0" duration="1" masseter="0.5"/>\n', 1, 11,
     r"unknown channel 'lips'"),
    ("missing-channel", '<MOVEMENT time="0" duration="1" masseter="0.5"/>\n', 1, 1, r"needs channel="),
    ("priority-unknown", '<CONFIG priority="speech,lips"/>\n', 1, 9, r"unknown channel 'lips' in priority"),
    ("priority-repeated", '<CONFIG priority="speech,emotion,speech"/>\n', 1, 9, r"'speech' appears twice"),
    ("set-twice", M + 'masseter="0.5" masseter="0.2"/>\n', 1, None, r"malformed markup|set twice"),
    ("base-and-side", M + 'zygomatic_major="0.5" zygomatic_major_l="0.2"/>\n', 1, 98, r"set twice"),
    ("nested-tags", '<MOVEMENT channel="emotion" time="0" duration="1"><MOVEMENT/></MOVEMENT>\n', 1, 1,
     r"single self-closing tag"),
    ("stray-text", 'hello <CONFIG tick_hz="100"/>\n', 1, 1, r"text outside a tag"),
    ("binary-garbage", b'\x7fELF\x02\x01\x01\x00\x00\x00<<\xff\xfe', 1, 1, r"not a text script"),
    ("bad-utf8", '<CONFIG tick_hz="100"/>\n'.encode() + b'<MOVEMENT channel="\xc3(" time="0"/>', 2, 20,
     r"not a text script"),
    ("tick-hz", '<CONFIG tick_hz="0"/>\n', 1, 9, r"tick_hz must be"),
    ("dmin-too-long", '<CONFIG dmin_offset="2"/>\n', 1, 1, r"looks ahead at most 63 ticks"),
    ("on-off", '<CONFIG random_blinks="maybe"/>\n', 1, 9, r"must be on or off"),
    ("second-config", '<CONFIG tick_hz="100"/>\n<CONFIG seed="3"/>\n', 2, 1, r"second <CONFIG>"),
    ("empty-number", M + 'masseter=""/>\n', 1, 76, r"finite number"),
]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mien", required=True)
    ap.add_argument("--cases", required=True)
    ap.add_argument("--examples", required=True)
    ap.add_argument("--emulator", default="")
    args = ap.parse_args()
    cmd = shlex.split(args.emulator.replace(";", " ")) + [args.mien]
    passed = failed = 0

    def check(name, cond, detail=""):
        nonlocal passed, failed
        if cond:
            passed += 1
            print("ok    " + name)
        else:
            failed += 1
            print("FAIL  " + name + (": " + detail if detail else ""))

    def run(*a):
        return subprocess.run(cmd + list(a), capture_output=True, timeout=120)

    with tempfile.TemporaryDirectory() as tmp:
        for name, text, line, col, pattern in BAD:
            path = os.path.join(tmp, name + ".xml")
            with open(path, "wb") as f:
                f.write(text if isinstance(text, bytes) else text.encode())
            for fmt in ("csv", "hash"):
                r = run("frames", path, "--format", fmt)
                err = r.stderr.decode(errors="replace")
                first = err.splitlines()[0] if err else ""
                m = re.match(re.escape(path) + r":(\d+):(\d+): error: (.*)", first)
                good = (r.returncode == 2 and r.stdout == b"" and m is not None and int(m.group(1)) == line
                        and (col is None or int(m.group(2)) == col) and re.search(pattern, m.group(3)) is not None
                        and all(re.match(re.escape(path) + r":\d+:\d+: error: ", ln) for ln in err.splitlines()))
                check("bad input %s (%s)" % (name, fmt), good,
                      "exit %d, stdout %d bytes, stderr %r" % (r.returncode, len(r.stdout), err[:300]))

        # Several problems: one line each.
        path = os.path.join(tmp, "many.xml")
        with open(path, "w") as f:
            f.write(M + 'masseter="2"/>\n<MOVEMENT channel="x" time="0" duration="1"/>\n<NOPE/>\n')
        r = run("frames", path)
        lines = r.stderr.decode().splitlines()
        check("one line per problem", r.returncode == 2 and len(lines) == 3 and r.stdout == b"", repr(lines))

        r = run("frames", os.path.join(tmp, "does-not-exist.xml"))
        check("missing file", r.returncode == 2 and b"does-not-exist.xml:1:1: error: cannot open" in r.stderr
              and r.stdout == b"", r.stderr.decode())
        r = run("frames")
        check("usage error exits 2", r.returncode == 2 and r.stdout == b"", r.stderr.decode())
        r = run("frames", path, "--format", "png")
        check("unknown format exits 2", r.returncode == 2 and r.stdout == b"", r.stderr.decode())

        # The good path: header, rows, hash stability, typographic quotes.
        path = os.path.join(tmp, "good.xml")
        with open(path, "w") as f:
            f.write('<CONFIG tick_hz="50" random_blinks="off" idle_motion="off" auto_signals="off"/>\n'
                    '<MOVEMENT channel=\u201cemotion\u201d time=\u201c0.2\u201d duration=\u201c1\u201d '
                    'zygomatic_major=\u201c0.6\u201d head_yaw="-0.5"/>\n')
        r = run("frames", path, "--format", "csv")
        rows = r.stdout.decode().splitlines()
        check("csv header", rows and rows[0] == "tick,time," + ",".join(NAMES), rows[0][:100] if rows else "")
        body = [row.split(",") for row in rows[1:]]
        check("csv rows tick 0..end", [int(b[0]) for b in body] == list(range(len(body))) and int(body[-1][0]) >= 60,
              str(len(body)))
        check("csv time is tick/tick_hz", all(abs(float(b[1]) - int(b[0]) / 50) < 1e-9 for b in body))
        check("csv values have 6 decimals", all(re.fullmatch(r"-?\d+\.\d{6}", v) for b in body for v in b[1:]))
        zl = NAMES.index("zygomatic_major_l") + 2
        hy = NAMES.index("head_yaw") + 2
        check("base name sets both sides, typographic quotes",
              abs(max(float(b[zl]) for b in body) - 0.6) < 1e-3 and
              abs(max(float(b[zl + 1]) for b in body) - 0.6) < 1e-3, "")
        check("signed values", abs(min(float(b[hy]) for b in body) + 0.5) < 1e-3)
        h1 = run("frames", path, "--format", "hash").stdout
        h2 = run("frames", path, "--format", "hash").stdout
        check("hash is one stable token", h1 == h2 and re.fullmatch(rb"0x[0-9a-f]{16}\n", h1) is not None, repr(h1))

        r = run("frames", path.replace("good", "empty"))
        with open(os.path.join(tmp, "empty.xml"), "w") as f:
            f.write("<!-- nothing -->\n")
        r = run("frames", os.path.join(tmp, "empty.xml"))
        check("empty script: one rest frame", r.returncode == 0 and len(r.stdout.decode().splitlines()) == 2)

        path = os.path.join(tmp, "warn.xml")
        with open(path, "w") as f:
            f.write('<CONFIG random_blinks="on"/>\n')
        r = run("frames", path)
        check("generators not yet built warn", r.returncode == 0 and b"warning: random_blinks" in r.stderr)

        for ex in sorted(os.listdir(args.examples)):
            if ex.endswith(".xml"):
                r = run("frames", os.path.join(args.examples, ex))
                check("example " + ex, r.returncode == 0 and r.stdout.count(b"\n") > 1, r.stderr.decode()[:200])

    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
