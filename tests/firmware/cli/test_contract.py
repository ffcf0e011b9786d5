#!/usr/bin/env python3
"""End-to-end tests of the `mien` CLI: the output contract and every class of
bad input (exit 2, `FILE:LINE:COL: error: ...` on stderr, nothing on stdout).
Prints 'N passed, N failed' and exits non-zero on any failure."""
import os
import re
import shutil
import sys
import tempfile
import wave

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
import mien_cli  # noqa: E402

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
    ("dmin-too-long", '<CONFIG dmin_offset="11"/>\n', 1, 9, r"dmin_offset of 11 s is 1100 ticks at 100 Hz; at most 1023 ticks"),
    # Every value range-checked, nothing wraps (a huge seconds value must not wrap to a small tick count).
    ("dmin-offset-wraps", '<CONFIG dmin_offset="42949673"/>\n', 1, 9, r"too large"),
    ("dmin-onset-huge", '<CONFIG dmin_onset="20000"/>\n', 1, 9, r"dmin_onset of 20000 s is 2000000 ticks at 100 Hz; at most 1048576"),
    ("dmin-at-1000hz", '<CONFIG tick_hz="1000" dmin_offset.masseter="1.5"/>\n', 1, 24, r"1500 ticks at 1000 Hz; at most 1023 ticks \(1.023 s\)"),
    ("tick-hz-too-low", '<CONFIG tick_hz="5"/>\n', 1, 9, r"tick_hz must be a whole number of Hz in 10..1000"),
    ("tick-hz-too-high", '<CONFIG tick_hz="2000"/>\n', 1, 9, r"10..1000"),
    ("on-off", '<CONFIG random_blinks="maybe"/>\n', 1, 9, r"must be on or off"),
    ("second-config", '<CONFIG tick_hz="100"/>\n<CONFIG seed="3"/>\n', 2, 1, r"second <CONFIG>"),
    ("empty-number", M + 'masseter=""/>\n', 1, 76, r"finite number"),
    # The speech channel: voices, phones, TextGrids.
    ("unknown-voice", '<PHONEME time="0" text="Hello." voice="xx-nowhere"/>\n', 1, 40, r"voice"),
    ("unknown-phoneme", '<PHONEME time="0" phones="h:80 QQ:60 l:70"/>\n', 1, 32, r"phones: .*QQ|unknown"),
    ("zero-duration-phone", '<PHONEME time="0" phones="h:80 @:0"/>\n', 1, None, r"phones: "),
    ("garbage-phones", '<PHONEME time="0" phones="h80 @:60"/>\n', 1, None, r"phones: "),
    ("missing-textgrid", '<PHONEME time="0" textgrid="no-such.TextGrid"/>\n', 1, 29, r"TextGrid .*no-such.TextGrid"),
    # A malformed TextGrid is reported at its own line (tests/firmware/cli/test_export.py).
    ("missing-wav", '<PHONEME time="0" textgrid="good.TextGrid" audio="no-such.wav"/>\n', 1, 51, r"audio: .*no-such.wav"),
    ("overlapping-utterances", '<PHONEME time="0" text="This sentence takes a while to say."/>\n'
     '<PHONEME time="0.5" text="Overlap."/>\n', 2, 1, r"overlaps the one at line 1"),
    ("phoneme-no-source", '<PHONEME time="0"/>\n', 1, 1, r"needs one of text"),
    ("phoneme-two-sources", '<PHONEME time="0" text="a" phones="a:100"/>\n', 1, 1, r"not several"),
    ("phoneme-rate", '<PHONEME time="0" text="a" rate="5"/>\n', 1, 28, r"words per minute"),
    ("phoneme-voice-with-phones", '<PHONEME time="0" phones="a:100" voice="de"/>\n', 1, 1, r"apply to text"),
    ("phoneme-negative-time", '<PHONEME time="-1" text="a"/>\n', 1, 10, r"negative"),
    ("phoneme-unknown-attribute", '<PHONEME time="0" txt="a"/>\n', 1, 19, r"unknown PHONEME attribute 'txt'.*text"),
    ("emotion-unknown", '<EMOTIONDISPLAY time="0" duration="2" Joy="0.5"/>\n', 1, 39, r"unknown EMOTIONDISPLAY .*Happiness"),
    ("emotion-range", '<EMOTIONDISPLAY time="0" duration="2" Surprise="1.5"/>\n', 1, 39, r"intensities are in \[0, 1\]"),
    # The generators' elements: BLINK, CONVSIGNAL, GAZE, HEAD.
    ("blink-no-time", '<BLINK duration="0.3"/>\n', 1, 1, r"BLINK needs time="),
    ("blink-too-long", '<BLINK time="0" duration="2"/>\n', 1, 1, r"a blink lasts at most 1 s"),
    ("blink-unknown-attribute", '<BLINK time="0" duraton="0.2"/>\n', 1, 17, r"unknown BLINK attribute 'duraton'.*did you mean 'duration'"),
    ("blink-negative", '<BLINK time="-1"/>\n', 1, 8, r"time must not be negative"),
    ("convsignal-no-type", '<CONVSIGNAL time="0" duration="1"/>\n', 1, 1, r"CONVSIGNAL needs type=\"brow_raise\|brow_frown"),
    ("convsignal-no-duration", '<CONVSIGNAL time="0" type="nod"/>\n', 1, 1, r"CONVSIGNAL needs duration="),
    ("convsignal-unknown-type", '<CONVSIGNAL time="0" duration="1" type="brow_rise"/>\n', 1, 35,
     r"unknown CONVSIGNAL type 'brow_rise'; types are .*did you mean 'brow_raise'"),
    ("convsignal-tilt", '<CONVSIGNAL time="0" duration="1" type="tilt"/>\n', 1, 35, r"unknown CONVSIGNAL type 'tilt'"),
    ("convsignal-intensity", '<CONVSIGNAL time="0" duration="1" type="nod" intensity="1.5"/>\n', 1, 46,
     r"intensities are in \[0, 1\]"),
    ("gaze-no-angle", '<GAZE time="0" duration="1"/>\n', 1, 1, r"GAZE needs yaw="),
    ("gaze-range", '<GAZE time="0" duration="1" yaw="1.5"/>\n', 1, 29, r"yaw=\"1.5\" is out of range: angles are in \[-1, 1\]"),
    ("gaze-unknown", '<GAZE time="0" duration="1" yaw="0.1" pich="0.2"/>\n', 1, 39, r"unknown GAZE attribute 'pich'.*'pitch'"),
    ("gaze-nested", '<GAZE time="0" duration="3" yaw="0.5"/>\n<GAZE time="1" duration="1" yaw="-0.5"/>\n', 2, 1,
     r"nested inside the gaze movement at line 1"),
    ("head-no-angle", '<HEAD time="0" duration="1"/>\n', 1, 1, r"HEAD needs pitch=, yaw= and/or roll="),
    ("head-both-forms", '<HEAD type="nod" time="0" duration="1" yaw="0.2"/>\n', 1, 1, r"not both"),
    ("head-unknown-type", '<HEAD type="nodd" time="0" duration="1"/>\n', 1, 7, r"unknown HEAD type 'nodd'; types are nod\|shake\|tilt.*'nod'"),
    ("head-repeat", '<HEAD type="shake" time="0" duration="1" repeat="0"/>\n', 1, 42, r"repeat must be a whole number in 1..10"),
    ("head-repeat-without-type", '<HEAD time="0" duration="1" yaw="0.2" repeat="2"/>\n', 1, 1, r"go with HEAD type="),
    ("head-lexeme-onset", '<HEAD type="nod" time="0" duration="1" onset="0.2"/>\n', 1, 1, r"own shape"),
    ("head-range", '<HEAD time="0" duration="1" roll="-2"/>\n', 1, 29, r"angles are in \[-1, 1\]"),
    ("head-nested", '<HEAD time="0" duration="3" yaw="0.5"/>\n<HEAD type="nod" time="1" duration="0.5"/>\n', 2, 1,
     r"nested inside the head movement at line 1"),
    ("head-no-time", '<HEAD type="tilt" duration="1"/>\n', 1, 1, r"HEAD needs time="),
    ("unknown-tag-suggests", '<BLNK time="0"/>\n', 1, 1, r"unknown tag <BLNK>.*did you mean 'BLINK'"),
]


def main():
    args = mien_cli.arguments("examples")
    run = mien_cli.Mien(args)
    check = mien_cli.Checks()

    with tempfile.TemporaryDirectory() as tmp:
        mien_cli.write(os.path.join(tmp, "bad.TextGrid"), 'File type = "ooTextFile"\nObject class = "TextGrid"\n\nxmin = zero\n')
        shutil.copy(os.path.join(args.examples, "recorded", "hello.TextGrid"), os.path.join(tmp, "good.TextGrid"))
        # Every case as CSV; the sampled run (MIEN_TEST_SAMPLE) checks the
        # hash format on a sample of them, the same code path after parsing.
        hashed = set(name for name, *_ in mien_cli.sampled(BAD, key=lambda case: case[0]))
        for name, text, line, col, pattern in BAD:
            path = mien_cli.write(os.path.join(tmp, name + ".xml"), text)
            for fmt in ("csv", "hash") if name in hashed else ("csv",):
                good, detail = mien_cli.bad_input(run("frames", path, "--format", fmt), path, line, col, pattern)
                check("bad input %s (%s)" % (name, fmt), good, detail)

        # Several problems: one line each.
        path = mien_cli.write(os.path.join(tmp, "many.xml"),
                              M + 'masseter="2"/>\n<MOVEMENT channel="x" time="0" duration="1"/>\n<NOPE/>\n')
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
        path = mien_cli.write(os.path.join(tmp, "good.xml"),
                              '<CONFIG tick_hz="50" random_blinks="off" idle_motion="off" auto_signals="off"/>\n'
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

        r = run("frames", mien_cli.write(os.path.join(tmp, "empty.xml"), "<!-- nothing -->\n"))
        check("empty script: one rest frame", r.returncode == 0 and len(r.stdout.decode().splitlines()) == 2)

        # The generators are on by default; all off is the paper's equations alone.
        def columns(script, names):
            p = mien_cli.write(os.path.join(tmp, "gen.xml"), script)
            r = run("frames", p)
            rows = r.stdout.decode().splitlines()
            head = rows[0].split(",")
            return r.returncode, [[float(row.split(",")[head.index(n)]) for row in rows[1:]] for n in names]
        still = '<MOVEMENT channel="emotion" time="0" duration="12" zygomatic_major="0.5"/>\n'
        rc, (lid, yaw, pitch) = columns(still, ["orbicularis_oculi_palpebralis_l", "eye_yaw", "head_pitch"])
        check("generators on by default: blinks, saccades, head drift",
              rc == 0 and max(lid) > 0.9 and max(map(abs, yaw)) > 0.01 and max(map(abs, pitch)) > 0.001,
              "lid %.2f yaw %.3f head %.3f" % (max(lid), max(map(abs, yaw)), max(map(abs, pitch))))
        rc, cols = columns('<CONFIG random_blinks="off" idle_motion="off" auto_signals="off"/>\n' + still,
                           ["orbicularis_oculi_palpebralis_l", "eye_yaw", "head_pitch"])
        check("generators off: nothing but the script", rc == 0 and all(max(map(abs, c)) == 0 for c in cols))
        # A manipulator channel busy end to end (chained, none nested) with the
        # blink generator on: valid, the generated blinks fit around it.
        busy = "".join('<MOVEMENT channel="manipulator" time="%.1f" duration="0.6" onset="0.2" offset="0.2" '
                       'orbicularis_oculi_palpebralis="0.3"/>\n' % (i * 0.5) for i in range(40))
        r = run("frames", mien_cli.write(os.path.join(tmp, "busy.xml"), busy))
        check("a busy manipulator channel stays valid with the generators on",
              r.returncode == 0 and b":0:" not in r.stderr, r.stderr.decode()[-300:])
        # The last frame is a face at rest (docs/generators.md, "The end is a face at rest").
        rc, cols = columns(still, ["orbicularis_oculi_palpebralis_l", "eye_yaw", "eye_pitch", "head_pitch", "head_yaw",
                                   "head_roll"])
        check("the last frame is at rest", rc == 0 and all(abs(c[-1]) <= 0.01 for c in cols), str([c[-1] for c in cols]))

        examples = sorted(os.path.join(d, f) for d, _, fs in os.walk(args.examples) for f in fs if f.endswith(".xml"))
        check("examples found", len(examples) >= 5, str(examples))
        for ex in mien_cli.sampled(examples, key=lambda ex: os.path.relpath(ex, args.examples)):
            r = run("frames", ex)
            check("example " + os.path.relpath(ex, args.examples), r.returncode == 0 and r.stdout.count(b"\n") > 1,
                  r.stderr.decode()[:200])

        # mien phonemes: the paper's example.
        paper = mien_cli.write(os.path.join(tmp, "paper.xml"),
                               '<PHONEME time=\u201c0.5\u201d text=\u201cOh really? I like it very much.\u201d />\n'
                               '<EMOTIONDISPLAY time=\u201c0\u201d duration=\u201c2.0\u201d Surprise=\u201c0.7\u201d />\n')
        r = run("phonemes", paper)
        rows = [ln.split("\t") for ln in r.stdout.decode().splitlines()]
        check("phonemes: header", r.returncode == 0 and rows and rows[0] == ["start", "end", "phoneme", "ipa", "viseme"],
              r.stderr.decode()[:200])
        body = rows[1:]
        times = [(float(a[0]), float(a[1])) for a in body]
        check("phonemes: contiguous, in time order, from the utterance's time",
              len(body) > 10 and abs(times[0][0] - 0.5) < 1e-6 and
              all(abs(times[i][1] - times[i + 1][0]) < 1e-6 and times[i][0] < times[i][1] for i in range(len(times) - 1)))
        check("phonemes: opens and closes with silence", body[0][4] == "sil" and body[-1][4] == "sil")
        check("phonemes: oU is rounded, v is labiodental",
              any(a[2] == "oU" and a[4] == "oh+ou" for a in body) and any(a[2] == "v" and a[4] == "FF" for a in body),
              str(body[:4]))
        check("phonemes: mnemonics carry no stress marks", all("'" not in a[2] and "," not in a[2] for a in body))

        # espeak-ng without its data: one diagnostic that names the package.
        nodata = os.path.join(tmp, "nodata")
        os.makedirs(os.path.join(nodata, "espeak-ng-data"))
        r = run("frames", paper, env=dict(os.environ, ESPEAK_DATA_PATH=nodata))
        err = r.stderr.decode().splitlines()
        check("espeak-ng failing to initialise: exit 2, one line naming espeak-ng-data",
              r.returncode == 2 and r.stdout == b"" and len(err) == 1 and
              re.match(re.escape(paper) + r":1:1: error: .*espeak-ng-data", err[0]) is not None, repr(err))

        # Hand-written phones at time 0: the lead-in silence is cut at 0, no empty rows.
        ph0 = mien_cli.write(os.path.join(tmp, "ph0.xml"), '<PHONEME time="0" phones="h:80 @:60 l:70 oU:250"/>\n')
        r = run("phonemes", ph0)
        rows0 = [ln.split("\t") for ln in r.stdout.decode().splitlines()[1:]]
        check("phonemes: phones keep their times, no empty segments",
              r.returncode == 0 and rows0[0][2] == "h" and float(rows0[0][0]) == 0 and abs(float(rows0[0][1]) - 0.08) < 1e-9
              and all(float(a[1]) > float(a[0]) for a in rows0) and rows0[-1][4] == "sil", str(rows0[:2]))

        # mien speak: a WAV aligned with the frames.
        wav = os.path.join(tmp, "paper.wav")
        r = run("speak", paper, "-o", wav)
        ok = r.returncode == 0 and os.path.exists(wav)
        check("speak: writes a WAV", ok, r.stderr.decode()[:200])
        if ok:
            with wave.open(wav) as w:
                rate, n, data = w.getframerate(), w.getnframes(), w.readframes(w.getnframes())
            samples = [int.from_bytes(data[i:i + 2], "little", signed=True) for i in range(0, len(data), 2)]
            first = next(i for i, v in enumerate(samples) if v != 0)
            frames = run("frames", paper).stdout.decode().splitlines()
            speech_start = next(float(a[0]) for a in body if a[4] != "sil")
            check("speak: 22050 Hz mono, as long as the frames", rate == 22050 and abs(n / rate - (len(frames) - 1) / 100) < 0.02,
                  "%d Hz, %.3f s vs %d frames" % (rate, n / rate, len(frames) - 1))
            check("speak: sound starts with the first phoneme (A/V offset <= one tick)",
                  abs(first / rate - speech_start) <= 0.01, "audio %.4f s, phoneme %.4f s" % (first / rate, speech_start))
            check("speak: silent before the utterance's time", all(v == 0 for v in samples[:int(0.5 * rate)]))
        out = os.path.join(tmp, "never.wav")
        r = run("speak", os.path.join(tmp, "unknown-voice.xml"), "-o", out)
        check("speak: bad input writes no file", r.returncode == 2 and not os.path.exists(out)
              and not os.path.exists(out + ".partial"), r.stderr.decode()[:200])

        # A recording: the TextGrid's phones with a WAV of the same take.
        take = os.path.join(tmp, "take.wav")
        phones_script = mien_cli.write(os.path.join(tmp, "take.xml"), '<PHONEME time="0" text="Hello world."/>\n')
        run("speak", phones_script, "-o", take)
        rec = mien_cli.write(os.path.join(tmp, "rec.xml"),
                             '<PHONEME time="1" textgrid="good.TextGrid" audio="take.wav"/>\n')
        r = run("speak", rec, "-o", os.path.join(tmp, "rec.wav"))
        ok = r.returncode == 0
        if ok:
            with wave.open(os.path.join(tmp, "rec.wav")) as w:
                data = w.readframes(w.getnframes())
            samples = [int.from_bytes(data[i:i + 2], "little", signed=True) for i in range(0, len(data), 2)]
            with wave.open(take) as w:
                tdata = w.readframes(w.getnframes())
            ok = data[2 * 22050:2 * 22050 + len(tdata)] == tdata and all(v == 0 for v in samples[:22050])
        check("speak: a recording plays from its PHONEME's time", ok, r.stderr.decode()[:200])
        r = run("frames", rec)
        check("frames: TextGrid lip sync", r.returncode == 0, r.stderr.decode()[:200])

        # mien trace: the same run as mien frames, one parameter explained.
        fig7 = os.path.join(args.examples, "paper-figure7.xml")
        frames = [ln.split(",") for ln in run("frames", fig7).stdout.decode().splitlines()]
        for param in ("zygomatic_major_l", "orbicularis_oris_funneler", "masseter"):
            r = run("trace", fig7, "--param", param)
            rows = [ln.split("\t") for ln in r.stdout.decode().splitlines()]
            col = frames[0].index(param)
            check("trace %s: header tick, time, ..., final" % param,
                  r.returncode == 0 and rows and rows[0][:2] == ["tick", "time"] and rows[0][-1] == "final"
                  and "speech_by" in rows[0] and "emotion_limit" in rows[0], r.stderr.decode()[:200])
            check("trace %s: final == frames on every tick" % param,
                  len(rows) == len(frames) and all(t[0] == f[0] and t[-1] == f[col] for t, f in zip(rows[1:], frames[1:])),
                  "%d vs %d rows" % (len(rows), len(frames)))
        r = run("trace", fig7, "--param", "zygomatic_major_l", "--from", "1.3", "--to", "1.9")
        rows = [ln.split("\t") for ln in r.stdout.decode().splitlines()]
        head = rows[0] if rows else []
        body = [dict(zip(head, t)) for t in rows[1:]]
        check("trace --from/--to: only those ticks", body and body[0]["tick"] == "130" and body[-1]["tick"] == "190",
              str([b.get("tick") for b in body[:1] + body[-1:]]))
        blocked = [b for b in body if b["emotion_limit"] == "blocked"]
        check("trace: the smile is blocked at the v of 'very' by the speech channel's funneler",
              blocked and all(b["emotion_by"] == "speech:orbicularis_oris_funneler" and b["final"] == "0.000000"
                              and float(b["emotion"]) > 0.5 for b in blocked), str(blocked[:1]))
        ahead = [b for b in body if b["emotion_limit"] == "\u03a8\u2192"]
        check("trace: released early (\u03a8\u2192) before the block, by the same funneler",
              ahead and all(float(b["emotion_resolved"]) < float(b["emotion"]) and b["emotion_by"] ==
                            "speech:orbicularis_oris_funneler" for b in ahead)
              and int(ahead[-1]["tick"]) < int(blocked[0]["tick"]), str(ahead[:1]))
        rows = [ln.split("\t") for ln in run("trace", fig7, "--param", "zygomatic_major_l").stdout.decode().splitlines()]
        body = [dict(zip(rows[0], t)) for t in rows[1:]]
        back = [b for b in body if b["emotion_limit"] == "\u03a8\u2190"]
        check("trace: the smile comes back under \u03a8\u2190 after the last block, then is free at full level",
              back and all(float(b["emotion_resolved"]) < float(b["emotion"]) for b in back) and
              any(b["final"] == "1.000000" and b["emotion_limit"] == "-" and int(b["tick"]) > int(back[-1]["tick"])
                  for b in body), str(back[:1]))
        # The graded rule: from the v the smile is lowered, not to 0, by the speech channel.
        fig7_graded = os.path.join(tmp, "figure7-graded.xml")
        with open(fig7, encoding="utf-8") as src, open(fig7_graded, "w", encoding="utf-8") as dst:
            text = src.read()
            check("figure 7's example asks for the paper's rule", 'resolution="paper"' in text)
            dst.write(text.replace('resolution="paper"', 'resolution="graded"'))
        rows = [ln.split("\t") for ln in run("trace", fig7_graded, "--param", "zygomatic_major_l", "--from", "1.3",
                                             "--to", "1.9").stdout.decode().splitlines()]
        body = [dict(zip(rows[0], t)) for t in rows[1:]] if rows else []
        lowered = [b for b in body if b["emotion_limit"] == "lowered"]
        check("trace: graded lowers the smile at the v of 'very' partly, labelled 'lowered'",
              lowered and lowered[0]["emotion_by"] == "speech:orbicularis_oris_funneler" and
              all(b["emotion_by"].startswith("speech:") and 0 < float(b["final"]) < 1 for b in lowered),
              str(body[20:21]))
        r = run("trace", fig7, "--param", "zygomatic_majr")
        check("trace: unknown --param exits 2 with a suggestion", r.returncode == 2 and r.stdout == b"" and
              b"did you mean 'zygomatic_major_l'" in r.stderr, r.stderr.decode())
        r = run("trace", fig7, "--param", "masseter", "--from", "2", "--to", "1")
        check("trace: --from after --to exits 2", r.returncode == 2 and r.stdout == b"" and b"--from" in r.stderr,
              r.stderr.decode())
        r = run("trace", fig7, "--param", "masseter", "--from", "soon")
        check("trace: --from not a time exits 2", r.returncode == 2 and r.stdout == b"", r.stderr.decode())
        r = run("trace", os.path.join(tmp, "nested.xml"), "--param", "masseter")
        check("trace: bad script exits 2 with FILE:LINE:COL", r.returncode == 2 and r.stdout == b"" and
              re.match(rb".*nested.xml:2:1: error: ", r.stderr) is not None, r.stderr.decode())
        r = run("trace", fig7)
        check("trace: --param is required", r.returncode == 2 and r.stdout == b"", r.stderr.decode())

    return check.report()


if __name__ == "__main__":
    sys.exit(main())
