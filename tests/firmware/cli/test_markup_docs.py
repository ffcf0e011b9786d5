#!/usr/bin/env python3
"""Every ```xml example in docs/markup.md is a whole script that `mien frames
--format hash` plays (exit 0, one hash line); every tag the markup knows has
at least one example; the tick_hz range it quotes is the engine's (limits.hpp). Prints 'N passed, N failed'."""
import os
import re
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
import mien_cli  # noqa: E402

TAGS = ("CONFIG", "MOVEMENT", "PHONEME", "EMOTIONDISPLAY", "BLINK", "CONVSIGNAL", "GAZE", "HEAD")


def main():
    args = mien_cli.arguments("doc")
    run = mien_cli.Mien(args)
    check = mien_cli.Checks()
    examples = re.findall(r"^```xml\n(.*?)^```", mien_cli.read_text(args.doc), re.S | re.M)

    check("examples found", len(examples) >= len(TAGS), str(len(examples)))
    # The doc quotes the engine's tick-rate limits (engine/include/mien/engine/limits.hpp): the same numbers.
    limits = mien_cli.read_text(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "engine",
                                             "include", "mien", "engine", "limits.hpp"))
    rate = [re.search(r"k%sTickHz = (\d+);" % end, limits) for end in ("Min", "Max")]
    quoted = "%s..%s" % (rate[0].group(1), rate[1].group(1)) if all(rate) else "(limits.hpp not read)"
    check("tick_hz range as in limits.hpp: " + quoted, quoted in mien_cli.read_text(args.doc))
    for tag in TAGS:
        check("an example of <%s>" % tag, any(re.search(r"<%s[\s/]" % tag, e) for e in examples))
    with tempfile.TemporaryDirectory() as tmp:
        for i, text in enumerate(examples):
            path = mien_cli.write(os.path.join(tmp, "example%d.xml" % i), text)
            r = run("frames", path, "--format", "hash")
            first = text.strip().splitlines()[0][:60]
            check("example %d runs: %s" % (i, first),
                  r.returncode == 0 and re.fullmatch(rb"0x[0-9a-f]{16}\n", r.stdout) is not None,
                  "exit %d: %s" % (r.returncode, r.stderr.decode(errors="replace")[:300]))
    return check.report()


if __name__ == "__main__":
    sys.exit(main())
