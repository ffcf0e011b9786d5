#!/usr/bin/env python3
"""`mien serve --replay` of hand-written recordings: a request recorded at any
tick from 0 on plays, including those before the first frame's head (1 to
the lookahead, which a live run never records: its first placement is the
lookahead + 1). Prints 'N passed, N failed'."""
import csv
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
import mien_cli  # noqa: E402

LOOK = json.dumps({"type": "look", "yaw": 0.3, "head": 0})
STATE = json.dumps({"type": "state"})


def check_early_lines(run, check, tmp):
    for tick in (0, 1, 5, 30, 31, 60):
        rec = mien_cli.write(os.path.join(tmp, "early_%d.ndjson" % tick),
                             json.dumps({"tick": tick, "line": LOOK}) + "\n" +
                             json.dumps({"tick": 150, "line": STATE}) + "\n" + json.dumps({"end": 200}) + "\n")
        out = os.path.join(tmp, "early_%d.csv" % tick)
        r = run("serve", "--headless", "--no-idle", "--no-audio", "--replay", rec, "--frames", out, text=True)
        states = [json.loads(x) for x in r.stdout.splitlines() if '"state"' in x]
        with open(out, newline="") as f:
            rows = list(csv.DictReader(f))
        reached = [int(x["tick"]) for x in rows if abs(float(x["eye_yaw"]) - 0.3) < 0.001]
        check("a look recorded at tick %d plays (the eyes reach it, nothing late)" % tick,
              r.returncode == 0 and reached and states and states[0].get("late_movements") == 0,
              (r.returncode, reached[:1], states, r.stderr[-300:]))


def main():
    args = mien_cli.arguments()
    run = mien_cli.Mien(args)
    check = mien_cli.Checks()
    with tempfile.TemporaryDirectory() as tmp:
        check_early_lines(run, check, tmp)
    return check.report()


if __name__ == "__main__":
    sys.exit(main())
