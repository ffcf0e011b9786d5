#!/usr/bin/env python3
"""`mien serve --replay` of hand-written recordings (no wall clock): requests
all at tick 0 against the equivalent script; the idle life between and
around requests (blinks, gaze, the head's drift, the eyes' reflex); a
markup BLINK against a say's sentence-end blink; and a request recorded at
any tick from 0 on, including those before the first frame's head (1 to
the lookahead, which a live run never records: its first placement is the
lookahead + 1); a barge-in (an interrupt and a say sent together) live and
in its replay. Prints 'N passed, N failed'."""
import csv
import json
import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
import mien_cli  # noqa: E402
from live_client import check_replays, lip_columns, replay  # noqa: E402

HZ = 100
LOOK = json.dumps({"type": "look", "yaw": 0.3, "head": 0})
STATE = json.dumps({"type": "state"})


def of(events, kind, rid=None):
    return [e for e in events if e.get("event") == kind and (rid is None or e.get("id") == rid)]


def check_script_equivalence(run, check, tmp):
    """Requests all at tick 0 (a hand-written recording) = the script with the same tags.

    Two cases. Tags and a say, without auto signals: the engine's side. A say
    alone, with them: the signals from its words. (Together they can differ:
    a script's signals may come before a scripted movement on their channel,
    while a live channel's queue only grows at its end, so there a signal
    earlier than a queued movement is left out.)"""
    tags = ['<EMOTIONDISPLAY time="0.1" duration="1.5" happiness="0.8"/>',
            '<CONVSIGNAL time="0.4" duration="0.8" type="brow_raise"/>', '<HEAD type="nod" time="0.9" duration="0.6"/>']
    say = '<PHONEME time="0" text="Nice to meet you." voice="en-us"/>'
    say_request = {"type": "say", "text": "Nice to meet you.", "voice": "en-us"}
    cases = [("tags and a say, no auto signals", [{"type": "markup", "markup": t} for t in tags] + [say_request],
              ' auto_signals="off"', tags, ["--no-auto-signals"]),
             ("a say with its auto signals", [say_request], "", [], [])]
    for k, (name, lines, config, script_tags, flags) in enumerate(cases):
        rec = mien_cli.write(os.path.join(tmp, "at0-%d.ndjson" % k),
                             "".join(json.dumps({"tick": 0, "line": json.dumps(l)}) + "\n" for l in lines))
        script = mien_cli.write(os.path.join(tmp, "same-%d.xml" % k), '<CONFIG random_blinks="off" idle_motion="off"%s/>\n'
                                % config + "".join(t + "\n" for t in script_tags) + say + "\n")
        out = os.path.join(tmp, "at0-%d.csv" % k)
        r = run("serve", "--headless", *flags, "--replay", rec, "--frames", out, text=True)
        s = run("frames", script, text=True)
        check("%s: the equivalent script plays" % name, s.returncode == 0 and r.returncode == 0, s.stderr + r.stderr)
        live_rows = mien_cli.read_text(out).splitlines()
        script_rows = s.stdout.splitlines()
        n = min(len(live_rows), len(script_rows))
        # The longer may go on only at rest (a script runs to the end of its audio;
        # columns 0 and 1 are tick and time).
        tail = (live_rows if len(live_rows) > n else script_rows)[n:]
        at_rest = all(abs(float(v)) <= 0.001 for row in tail for v in row.split(",")[2:])
        check("%s: requests at tick 0 = the script, frame for frame (%d frames, then %d at rest)" % (name, n, len(tail)),
              n > 100 and live_rows[:n] == script_rows[:n] and at_rest,
              next((i for i in range(n) if live_rows[i] != script_rows[i]), "lengths %d %d" % (len(live_rows), len(script_rows))))


def check_idle_life(run, check, tmp):
    """Between and around requests the face blinks, looks about and drifts (replayed: no wall clock)."""
    events, (header, rows), code, err = replay(run, tmp, "idle", [], idle_until=60 * HZ)
    check("idle: a minute of idle life replays", code == 0 and len(rows) >= 60 * HZ, err[-300:])
    if not rows:
        return
    col = {n: i for i, n in enumerate(header)}
    lid = col["orbicularis_oculi_palpebralis_l"]
    blinks = sum(1 for i in range(1, len(rows)) if rows[i][lid] >= 0.5 > rows[i - 1][lid])
    check("idle: %d blinks a minute listening (10..25; the generator's median 17)" % blinks, 10 <= blinks <= 25)
    for name in ("eye_yaw", "eye_pitch", "head_pitch", "head_yaw", "head_roll"):
        c = col[name]
        still = longest = 0
        for i in range(1, len(rows)):
            still = still + 1 if rows[i][c] == rows[i - 1][c] else 0
            longest = max(longest, still)
        check("idle: %s moves (range %.3f), never still for more than 6 s (longest %d ticks)"
              % (name, max(r[c] for r in rows) - min(r[c] for r in rows), longest),
              max(r[c] for r in rows) - min(r[c] for r in rows) > 0.02 and longest < 6 * HZ)
    worst = max(abs(rows[i][col[n]] - rows[i - 1][col[n]]) for i in range(1, len(rows))
                for n in ("head_pitch", "head_yaw", "head_roll"))
    check("idle: the head drifts, no step over 0.02 a tick (worst %.4f)" % worst, worst <= 0.02)

    # Around requests: a look holds the gaze; a say plays; the idle life goes on after both.
    lines = [(500, {"type": "look", "id": "l", "yaw": 0.4, "head": 0}),
             (1500, {"type": "say", "id": "s", "text": "Hello there, how are you?"}),
             (1600, {"type": "markup", "markup": '<HEAD type="nod" time="0" duration="0.5"/>'})]
    events, (header, rows), code, err = replay(run, tmp, "idle-requests", lines, idle_until=40 * HZ)
    check("idle with requests: no error, every request ends", code == 0 and not of(events, "error") and
          len(of(events, "ended")) == 3, of(events, "error")[:2] or err[-300:])
    if rows:
        ey, ep, hy, hp = col["eye_yaw"], col["eye_pitch"], col["head_yaw"], col["head_pitch"]
        # The eyes' reflex: the world gaze (eye + head; pitch in degrees, the
        # eyes' 30 a unit against the head's 40) stays on the look's target
        # while the idle head drifts and the markup nods.
        off = max(max(abs(r[ey] + r[hy] - 0.4) * 40, abs(r[ep] * 30 + r[hp] * 40)) for r in rows[600:4000])
        drift = max(r[hy] for r in rows[600:4000]) - min(r[hy] for r in rows[600:4000])
        check("idle with requests: the look holds the world gaze on its target (0.4) while the head drifts by %.1f deg "
              "(off by %.3f deg at most)" % (drift * 40, off), off < 0.05 and drift * 40 > 0.5)
        end = of(events, "ended", "s")[0]["tick"] if of(events, "ended", "s") else 4000
        check("idle with requests: the head drifts on after the say (from tick %d)" % end,
              len({round(r[hp], 4) for r in rows[end + 100:]}) > 20)
    # A look that turns the head by a share: the eyes end at the target − the head.
    events, (header, rows), code, err = replay(run, tmp, "look-head", [(100, {"type": "look", "yaw": 0.4, "head": 0.5})],
                                               idle_until=10 * HZ)
    if rows:
        at = rows[300:900]
        check("a look with head 0.5: head at 0.2, eyes at 0.4 - the head (%.4f, %.4f)" % (at[0][hy], at[0][ey]),
              all(abs(r[hy] - 0.2) < 1e-3 and abs(r[ey] + r[hy] - 0.4) < 1e-3 for r in at), err[-300:])
    events, (header, rows), code, err = replay(run, tmp, "still", [], "--no-idle", idle_until=10 * HZ)
    check("--no-idle: the face stays at rest", code == 0 and rows and
          all(v == 0 for r in rows for v in r[2:]), err[-300:])


def check_blink_gives_way(run, check, tmp):
    """A markup BLINK before a say's queued sentence-end blink is placed; the generated blink gives way."""
    lines = [(0, {"type": "say", "id": "s", "text": "Hello there."}),
             (10, {"type": "markup", "id": "b", "markup": '<BLINK time="0.6"/>'})]
    events, (header, rows), code, err = replay(run, tmp, "blink-way", lines, "--no-idle")
    check("a BLINK before a say's sentence-end blink is placed (no error)",
          code == 0 and not of(events, "error") and len(of(events, "ended", "b")) == 1,
          of(events, "error")[:1] or err[-300:])
    if rows:
        lid = {n: i for i, n in enumerate(header)}["orbicularis_oculi_palpebralis_l"]
        shut = [i for i in range(1, len(rows)) if rows[i][lid] >= 0.5 > rows[i - 1][lid]]
        check("... and it blinks at its time (tick 70; the eyes close at %s)" % shut[:3],
              any(70 <= t <= 85 for t in shut), shut)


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


def first_word(events, rid):
    words = of(events, "word", rid)
    return words[0]["tick"] if words else None


def largest_lip_step(rows, header):
    cols = lip_columns(header)
    return max((abs(rows[i][c] - rows[i - 1][c]) for i in range(1, len(rows)) for c in cols), default=1)


def check_barge_in_follows_the_cut(run, check, tmp):
    """examples/live/chat.py's barge-in: an interrupt and a say sent together
    while the face speaks. The say follows the cut behind the engine's head
    (its first word a lookahead before its placement, docs/live.md
    "Latency"), in a hand-written recording and live, and the live run's
    recording replays to its frames and events. So does a say 0.4 and 0.8 s
    after the interrupt, with nothing left on the lips' reach."""
    talk = {"type": "say", "id": "talk", "text": "We were talking about something rather long and winding, were we not?"}
    stop, say = {"type": "interrupt", "id": "stop"}, {"type": "say", "id": "next", "text": "Sorry, go on."}
    for after in (0, 4, 40, 80):
        events, (header, rows), code, err = replay(run, tmp, "barge_follow", [(31, talk), (120, stop), (120 + after, say)])
        first, behind = first_word(events, "next"), 120 + after - 30 + 1 + 5  # time 0 after the next emitted tick, then the lead-in
        check("barge-in, replayed: the say %d ticks after the interrupt sounds at %s (behind the head: %d..%d)" %
              (after, first, behind - 1, behind + 1), code == 0 and first is not None and abs(first - behind) <= 1, err[-300:])
        check("barge-in, replayed: no lip step over 0.2 a tick (worst %.3f)" % largest_lip_step(rows, header),
              code == 0 and largest_lip_step(rows, header) <= 0.2)

    record, live = os.path.join(tmp, "barge_live.ndjson"), os.path.join(tmp, "barge_live.csv")
    p = run.popen("serve", "--headless", "--stdio", "--no-audio", "--record", record, "--frames", live,
                  stdin=-1, stdout=-1)
    p.stdin.write((json.dumps(talk) + "\n").encode())
    events = []
    for _ in range(1200):  # 1 s into the speech, by the session's own ticks
        p.stdin.write(b'{"type":"state","id":"wait"}\n')
        p.stdin.flush()
        e = json.loads(p.stdout.readline())
        while e.get("event") != "state":
            events.append(e)
            e = json.loads(p.stdout.readline())
        if e.get("tick", 0) >= 130:
            break
        time.sleep(0.05)
    out, err = p.communicate((json.dumps(stop) + "\n" + json.dumps(say) + "\n").encode(), timeout=120)
    events += [json.loads(x) for x in out.decode().splitlines() if x.strip()]
    err = err.decode(errors="replace")
    check("barge-in, live: session ends (exit 0), no error", p.returncode == 0 and not of(events, "error"), err[-300:])
    recorded = [json.loads(x) for x in mien_cli.read_text(record).splitlines()]
    ticks = {json.loads(x["line"]).get("id"): x["tick"] for x in recorded if "line" in x}
    first, at, placed = first_word(events, "next"), ticks.get("stop"), ticks.get("next")
    if at is not None and placed is not None and placed - at <= 24:  # its synthesis within 0.24 s (it takes ms)
        check("barge-in, live: the say (placed %s, %s after the interrupt) sounds a lookahead before it (%s)" %
              (placed, placed - at, first), first is not None and placed - 26 <= first <= placed - 24)
    else:
        print("note  barge-in, live: the say came %s ticks after the interrupt: not behind the head" %
              (None if at is None or placed is None else placed - at))
    check_replays(run, check, tmp, "barge-in, live", record, events, err, live)


def main():
    args = mien_cli.arguments()
    run = mien_cli.Mien(args)
    check = mien_cli.Checks()
    with tempfile.TemporaryDirectory() as tmp:
        check_script_equivalence(run, check, tmp)
        check_idle_life(run, check, tmp)
        check_blink_gives_way(run, check, tmp)
        check_early_lines(run, check, tmp)
        check_barge_in_follows_the_cut(run, check, tmp)
    return check.report()


if __name__ == "__main__":
    sys.exit(main())
