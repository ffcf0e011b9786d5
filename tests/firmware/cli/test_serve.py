#!/usr/bin/env python3
"""`mien serve --headless --stdio`: every request kind end to end, word
events against `mien phonemes`, barge-in (interrupted, lips back to rest
without a jump), bad requests answered without ending the session, a flood,
record/replay equality, and every request example of docs/live.md (the
replays of hand-written recordings: test_serve_replay.py). Frame checks
use --replay (no wall clock); live runs are only checked for events.
Prints 'N passed, N failed'."""
import json
import os
import re
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
import mien_cli  # noqa: E402
from live_client import check_replays, frames, lip_columns, replay  # noqa: E402

HZ = 100


def serve(run, requests, *extra, raw=None):
    """Runs a live session over stdin; returns (events, stderr, exit)."""
    data = raw if raw is not None else "".join(json.dumps(r) + "\n" for r in requests).encode()
    p = run.popen("serve", "--headless", "--stdio", *extra, stdin=-1, stdout=-1)
    out, err = p.communicate(data, timeout=120)
    events = [json.loads(line) for line in out.decode().splitlines() if line.strip()]
    return events, err.decode(errors="replace"), p.returncode


def of(events, kind, rid=None):
    return [e for e in events if e.get("event") == kind and (rid is None or e.get("id") == rid)]


def check_kinds(run, check, tmp):
    events, err, code = serve(run, [
        {"type": "say", "id": "a", "text": "Hello there.", "voice": "en-us", "emotion": {"happiness": 0.6}},
        {"type": "markup", "id": "m", "markup": '<EMOTIONDISPLAY time="0" duration="0.5" surprise="0.5"/>', "after": "a"},
        {"type": "look", "id": "l", "yaw": 0.3, "pitch": -0.1},
        {"type": "state", "id": "s"},
    ])
    check("session ends with its input (exit 0)", code == 0, err[-300:])
    for rid in ("a", "m", "l"):
        check("%s: accepted, started, ended" % rid,
              all(len(of(events, k, rid)) == 1 for k in ("accepted", "started", "ended")),
              [e for e in events if e.get("id") == rid])
    words = of(events, "word", "a")
    check("say: a word event per word, in order", [w["text"] for w in words] == ["Hello", "there"], words)
    check("say: words between started and ended",
          all(of(events, "started", "a")[0]["tick"] <= w["tick"] <= of(events, "ended", "a")[0]["tick"] for w in words))
    check("markup after=a starts when a ends",
          of(events, "started", "m")[0]["tick"] >= of(events, "ended", "a")[0]["tick"])
    m = of(events, "accepted", "m")[0]
    check("markup: ends its duration after it starts", round((m["end"] - m["start"]) * HZ) == 50, m)
    st = of(events, "state", "s")
    check("state: tick, playing, queued, counters",
          len(st) == 1 and all(k in st[0] for k in ("tick", "playing", "queued", "late_movements", "head")), st)
    check("no errors or warnings", not of(events, "error") and not of(events, "warning"),
          of(events, "error") + of(events, "warning"))

    # Word times against `mien phonemes` of the same utterance: each word
    # starts where one of its phonemes does ("Hello" at h, "there" at D).
    script = mien_cli.write(os.path.join(tmp, "hello.xml"), '<PHONEME time="0" text="Hello there." voice="en-us"/>')
    r = run("phonemes", script, text=True)
    rows = [ln.split("\t") for ln in r.stdout.splitlines()[1:] if ln.strip()]
    starts = {x[2]: float(x[0]) for x in rows}
    check("word times = their first phoneme's start in `mien phonemes` (h, D)",
          len(words) == 2 and "h" in starts and "D" in starts and abs(words[0]["time"] - starts["h"]) <= 0.001
          and abs(words[1]["time"] - starts["D"]) <= 0.001, "phonemes %r, words %r" % (rows, words))


def check_bad_requests(run, check):
    big = '{"type":"say","text":"' + "a" * (1 << 20) + '"}'
    lines = [b"not json", b'{"type":"sya","text":"x"}', b'{"type":"say","txet":"x","text":"Hi."}',
             b'{"type":"say","text":5}', b'{"type":"markup","markup":"<EMOTIONDISPLAY time=\\"0\\" duration=\\"1\\" joy=\\"1\\"/>"}',
             b'{"type":"say","text":"\xff"}', big.encode(), b'[1,2]', b'{"type":"look","yaw":3}',
             b'{"type":"marks","id":"m"}', b'{"type":"say","id":"ok","text":"Fine."}']
    # One session (each costs its speech in wall time): the bad lines, a
    # line without a newline after 1 MB, then a flood of bad requests.
    n = 10000
    raw = b"\n".join(lines) + b"\n" + b"x" * (1 << 20) + b"y" * 1000 + b"\n" + b'{"type":"state"}\n' + \
        b'{"type":"nope"}\n' * n + b'{"type":"say","id":"after","text":"Still here."}\n'
    events, err, code = serve(run, None, raw=raw)
    errors = [e for e in of(events, "error") if e["request"] <= len(lines)]
    messages = [e["message"] for e in errors]
    check("bad requests: session survives (exit 0)", code == 0, err[-300:])
    check("bad requests: one error each", len(errors) == 9, messages)
    check("errors read like the CLI's: request N: line 1:COL: error: ...",
          all(re.match(r"request \d+: line 1:\d+: error: ", m) for m in messages), messages)
    check("not JSON at its column", any(m.startswith("request 1: line 1:") and "not JSON" in m for m in messages), messages)
    check("unknown type: did you mean", any("did you mean 'say'" in m for m in messages), messages)
    w = of(events, "warning")
    check("unknown field: a warning with a suggestion",
          len(w) == 1 and "did you mean 'text'" in w[0]["message"] and w[0]["message"].startswith("request 3: line 1:22:"), w)
    check("markup error at its column in the request",
          any(m.startswith("request 5: line 1:") and "joy" in m for m in messages), messages)
    check("invalid UTF-8 refused", any(m.startswith("request 6:") and "UTF-8" in m for m in messages), messages)
    check("a request of more than 1 MB refused", any(m.startswith("request 7:") and "1048576" in m for m in messages), messages)
    check("the good request after them plays", len(of(events, "ended", "ok")) == 1, events[-5:])

    k = len(lines) + 1  # the long line's request number
    check("a line without a newline after 1 MB: one error, then the next line",
          [e["request"] for e in of(events, "error") if k <= e["request"] <= k + 1] == [k] and
          len(of(events, "state")) == 1, [e.get("message")[:80] for e in of(events, "error") if e["request"] == k])
    flood = [e for e in of(events, "error") if e["request"] > k + 1]
    check("a flood of %d bad requests: %d errors, then a say plays" % (n, n),
          len(flood) == n and len(of(events, "ended", "after")) == 1, len(flood))


def check_interrupt_and_replay(run, check, tmp):
    record = os.path.join(tmp, "session.ndjson")
    live_frames = os.path.join(tmp, "live.csv")
    events, err, code = serve(run, [
        {"type": "say", "id": "long", "text": "This sentence is long enough to be cut off in the middle of a word, "
                                              "and then some more words follow it."},
        {"type": "say", "id": "queued", "text": "I never get said."},
        {"type": "interrupt", "id": "stop"},
        {"type": "say", "id": "next", "text": "Sorry."},
    ], "--record", record, "--frames", live_frames)
    check("interrupt: session ends (exit 0)", code == 0, err[-300:])
    check("interrupt: the speaking request is interrupted", len(of(events, "interrupted", "long")) == 1, events[:8])
    check("interrupt: the queued one too, and it never starts",
          len(of(events, "interrupted", "queued")) == 1 and not of(events, "started", "queued"))
    stop = of(events, "accepted", "stop")
    late_words = [w for w in of(events, "word", "long") if stop and w["tick"] >= stop[0]["tick"]]
    check("interrupt: no word of it from the interrupt on", stop and not late_words, late_words)
    check("the say after the interrupt plays", len(of(events, "ended", "next")) == 1)

    replay_a = check_replays(run, check, tmp, "interrupt", record, events, err, live_frames)
    header, rows = frames(replay_a)
    cols = lip_columns(header)
    worst = max((abs(rows[i][c] - rows[i - 1][c]) for i in range(1, len(rows)) for c in cols), default=1)
    check("lips: no step over 0.2 a tick through the barge-in (%d columns), worst %.3f" % (len(cols), worst),
          cols and worst <= 0.2)
    final = [max(abs(rows[-1][c]) for c in cols)] if rows else [1]
    check("lips at rest at the end", final[0] < 0.01, final)


def check_behind_and_replay(run, check, tmp):
    """A say with an emotion on a quiet face (2 s after the start): its speech
    behind the engine's head (the first word a lookahead before its
    placement), its smile from the placement on, and the recording replays
    to the same frames (docs/live.md, "Latency")."""
    record = os.path.join(tmp, "behind.ndjson")
    live_frames = os.path.join(tmp, "behind_live.csv")
    p = run.popen("serve", "--headless", "--stdio", "--no-audio", "--record", record, "--frames", live_frames,
                  stdin=-1, stdout=-1)
    for _ in range(1200):  # 2 s of the session's own ticks (a slow start, an emulator: later by the clock)
        p.stdin.write(b'{"type":"state","id":"wait"}\n')
        p.stdin.flush()
        if json.loads(p.stdout.readline()).get("tick", 0) >= 2 * HZ:
            break
        time.sleep(0.05)
    say = {"type": "say", "id": "e", "text": "Hello there.", "emotion": {"happiness": 0.7}}
    out, err = p.communicate((json.dumps(say) + "\n").encode(), timeout=120)
    events = [json.loads(x) for x in out.decode().splitlines() if x.strip()]
    err = err.decode(errors="replace")
    check("behind: session ends (exit 0), no error", p.returncode == 0 and not of(events, "error"), err[-300:])
    recorded = [json.loads(x) for x in mien_cli.read_text(record).splitlines()]
    placed = [x["tick"] for x in recorded if json.loads(x.get("line", "{}")).get("type") == "say"]
    words = of(events, "word", "e")
    first = words[0]["tick"] if words else None
    # Behind the head: time 0 at placed - 30 + 1 (100 Hz), the first sound espeak-ng's lead-in (5 ticks) later.
    check("behind: a say with an emotion sounds a lookahead before its placement (word at %s, placed %s)" % (first, placed),
          placed and first is not None and placed[0] - 26 <= first <= placed[0] - 24, words[:1])
    a = check_replays(run, check, tmp, "behind", record, events, err, live_frames)
    header, rows = frames(a)
    z = header.index("zygomatic_major_l") if "zygomatic_major_l" in header else None
    t = header.index("tick") if "tick" in header else 0
    at = placed[0] if placed else 0
    before = max((r[z] for r in rows if r[t] <= at), default=1) if z is not None else 1
    after = max((r[z] for r in rows if r[t] > at), default=0) if z is not None else 0
    check("behind: the smile from the placement on (%.3f up to it, %.3f after)" % (before, after),
          before == 0 and after > 0.2)


def check_barge_in(run, check, tmp):
    """A recorded session cut mid-word (interrupt at tick 120, speech under way): deterministic frames."""
    lines = [(0, {"type": "say", "id": "talk", "text": "We were talking about something rather long and winding."}),
             (120, {"type": "interrupt", "id": "stop"})]
    rec = mien_cli.write(os.path.join(tmp, "barge.ndjson"),
                         "".join(json.dumps({"tick": t, "line": json.dumps(l)}) + "\n" for t, l in lines))
    out = os.path.join(tmp, "barge.csv")
    r = run("serve", "--headless", "--replay", rec, "--frames", out, text=True)
    events = [json.loads(x) for x in r.stdout.splitlines()]
    check("barge-in replay runs", r.returncode == 0, r.stderr[-300:])
    check("barge-in: interrupted at tick 120", [e.get("tick") for e in of(events, "interrupted", "talk")] == [120], events[-4:])
    header, rows = frames(out)
    cols = lip_columns(header)
    # The speech cut (docs/live.md, "interrupt"): the lips fall from cut_tick = 120 − the lookahead.
    cut = of(events, "accepted", "stop")
    cut_tick, rest_tick = (cut[0].get("cut_tick", -1), cut[0].get("rest_tick", -1)) if cut else (-1, -1)
    check("barge-in: the speech cut at tick 90, at rest by 100 (%s, %s)" % (cut_tick, rest_tick),
          (cut_tick, rest_tick) == (90, 100))
    speaking = max(rows[cut_tick - 1][c] for c in cols) if 0 < cut_tick <= len(rows) else 0
    check("barge-in: the lips were moving at the cut (max %.2f)" % speaking, speaking > 0.05)
    worst = max((abs(rows[i][c] - rows[i - 1][c]) for i in range(1, len(rows)) for c in cols), default=1)
    check("barge-in: no lip step over 0.2 a tick, worst %.3f" % worst, worst <= 0.2)
    quiet = next((i for i in range(120, len(rows)) if all(abs(rows[j][c]) < 0.01 for j in range(i, len(rows)) for c in cols)), None)
    quiet = next((i for i in range(cut_tick, len(rows)) if all(abs(rows[j][c]) < 0.01 for j in range(i, len(rows)) for c in cols)), None) \
        if cut_tick > 0 else None
    check("barge-in: lips at rest from tick %s on (by the cut's rest_tick %s)" % (quiet, rest_tick),
          quiet is not None and quiet <= rest_tick and len(rows) - quiet > 10, len(rows))
    planned = of(events, "accepted", "talk")
    end = round(planned[0]["end"] * HZ) if planned else 0
    check("barge-in: the lips rest (tick %s) long before the utterance would have ended (tick %d)" % (quiet, end),
          quiet is not None and quiet < end - 50)


def check_bad_requests_leave_the_face(run, check, tmp):
    """The same recording with bad requests between the good ones: the same frames."""
    good = [(0, {"type": "say", "text": "Good morning."}),
            (60, {"type": "markup", "markup": '<EMOTIONDISPLAY time="0" duration="1" happiness="0.7"/>'})]
    bad = [(10, "{nope"), (20, json.dumps({"type": "markup", "markup": '<EMOTIONDISPLAY time="0" duration="0.2" joy="1"/>'})),
           (30, json.dumps({"type": "look", "yaw": 7})), (40, json.dumps({"type": "markup", "markup": "<CONFIG seed=\"3\"/>"}))]

    def play(lines, name):
        rec = mien_cli.write(os.path.join(tmp, name + ".ndjson"), "".join(
            json.dumps({"tick": t, "line": l if isinstance(l, str) else json.dumps(l)}) + "\n" for t, l in sorted(lines, key=lambda x: x[0])))
        out = os.path.join(tmp, name + ".csv")
        r = run("serve", "--headless", "--replay", rec, "--frames", out, text=True)
        return r, mien_cli.read_bytes(out)

    ra, a = play(good, "good")
    rb, b = play(good + bad, "with_bad")
    errors = [json.loads(x) for x in rb.stdout.splitlines() if '"error"' in x]
    check("bad requests between good ones: %d errors, the same frames" % len(errors),
          ra.returncode == 0 and rb.returncode == 0 and len(errors) == 4 and a == b and len(a) > 0,
          (len(errors), len(a), len(b)))


POLLY = [{"time": 0, "type": "sentence", "value": "Hello Bob."}, {"time": 6, "type": "word", "value": "Hello"},
         {"time": 6, "type": "viseme", "value": "k"}, {"time": 60, "type": "viseme", "value": "E"},
         {"time": 130, "type": "viseme", "value": "t"}, {"time": 190, "type": "viseme", "value": "o"},
         {"time": 330, "type": "word", "value": "Bob"}, {"time": 330, "type": "viseme", "value": "p"},
         {"time": 400, "type": "viseme", "value": "a"}, {"time": 560, "type": "viseme", "value": "p"},
         {"time": 640, "type": "viseme", "value": "sil"}]
CUES = {"mouthCues": [{"start": 0.0, "end": 0.3, "value": "X"}, {"start": 0.3, "end": 0.5, "value": "B"},
                      {"start": 0.5, "end": 0.8, "value": "D"}, {"start": 0.8, "end": 0.9, "value": "A"},
                      {"start": 0.9, "end": 1.3, "value": "C"}, {"start": 1.3, "end": 1.6, "value": "X"}]}


def check_marks(run, check, tmp):
    """marks + audio_started: the events, the audio's tick from the client's clock, record/replay bit for bit."""
    record = os.path.join(tmp, "marks.ndjson")
    live = os.path.join(tmp, "marks_live.csv")
    events, err, code = serve(run, [{"type": "marks", "id": "m", "marks": POLLY},
                                    {"type": "audio_started", "marks": "m", "time": 101.0, "clock": 100.0}],
                              "--record", record, "--frames", live)
    check("marks: session ends (exit 0), no error or warning",
          code == 0 and not of(events, "error") and not of(events, "warning"), events[:4] + [err[-200:]])
    check("marks: accepted, started, ended once each",
          all(len(of(events, k, "m")) == 1 for k in ("accepted", "started", "ended")), events)
    recorded = [json.loads(x) for x in mien_cli.read_text(record).splitlines()]
    # The audio 1 s after the clock read: the tick the output showed on the
    # wall clock as audio_started was handled (recorded as "shown") + 100.
    # It is not the placement tick - 33: that tick carries a margin that
    # grows on a loaded machine, which would make the lips late by as much.
    # (The mapping itself: live.Marks.* with a fake clock, and the Rhubarb
    # replay below.)
    started_line = [x for x in recorded if "audio_started" in x.get("line", "")]
    expected = started_line[0].get("shown", -200) + 100 if started_line else -1
    started = [e.get("tick") for e in of(events, "started", "m")]
    audio = started[0] if started else -1
    check("marks: the audio's tick %d = the tick shown when audio_started came + 1 s (%d)" % (audio, expected),
          audio == expected, started)
    words = of(events, "word", "m")
    check("marks: word events at the audio's tick + their time (audio at tick %d)" % audio,
          [(w["index"], w["text"], w["time"], w["tick"]) for w in words] ==
          [(0, "Hello", 0.006, audio + 1), (1, "Bob", 0.33, audio + 33)], words)
    check_replays(run, check, tmp, "marks", record, events, err, live)

    # The visemes on their ticks: a Rhubarb cue list whose audio starts at
    # tick 69 (a recording at tick 0 without "shown": 0 - 31 + 100, the
    # output's delay L + M, each frame computed just in time) against the
    # script that plays the same cues from 0.69 s.
    cues = mien_cli.write(os.path.join(tmp, "cues.json"), json.dumps(CUES))
    rec = mien_cli.write(os.path.join(tmp, "cues.ndjson"), "".join(json.dumps({"tick": 0, "line": json.dumps(l)}) + "\n" for l in [
        {"type": "marks", "id": "r", "marks": CUES}, {"type": "audio_started", "marks": "r", "time": 1.0, "clock": 0.0}]))
    out = os.path.join(tmp, "cues.csv")
    r = run("serve", "--headless", "--replay", rec, "--frames", out, text=True)
    script = mien_cli.write(os.path.join(tmp, "cues.xml"), '<CONFIG random_blinks="off" idle_motion="off"/>\n'
                            '<PHONEME time="0.69" rhubarb="%s"/>\n' % cues)
    f = run("frames", script, text=True)
    live_rows, script_rows = mien_cli.read_text(out).splitlines(), f.stdout.splitlines()
    n = min(len(live_rows), len(script_rows))
    started = [e.get("tick") for e in map(json.loads, r.stdout.splitlines()) if e.get("event") == "started"]
    check("rhubarb marks: the audio at tick 69, the frames = the script's with the cues at 0.69 s (%d frames)" % n,
          r.returncode == 0 and f.returncode == 0 and started == [69] and n > 150 and live_rows[:n] == script_rows[:n],
          (started, next((i for i in range(n) if live_rows[i] != script_rows[i]), None), r.stderr[-200:] + f.stderr[-200:]))


def check_bad_marks(run, check):
    """Bad marks and audio_started: one error each at its place, the session goes on."""
    short = [{"time": 0, "type": "viseme", "value": "a"}, {"time": 200, "type": "viseme", "value": "sil"}]
    text = json.dumps(short[0]) + "\n" + '{"time":5,"type":"viseme" "value":"p"}'
    reqs = [{"type": "marks", "id": "b1", "marks": [short[1], short[0]]},
            {"type": "marks", "id": "b2", "marks": [{"time": 0, "type": "viseme", "value": "Q"}]},
            {"type": "marks", "id": "b3", "marks": text},
            {"type": "marks", "id": "b4", "marks": [{"type": "viseme", "value": "p"}]},
            {"type": "marks", "marks": short},
            {"type": "audio_started", "marks": "nope", "time": 1},
            {"type": "marks", "id": "late", "marks": CUES},
            {"type": "audio_started", "marks": "late", "time": 5.0},
            {"type": "marks", "id": "ok", "marks": POLLY},
            {"type": "audio_started", "marks": "ok", "time": 3.0, "clock": 0.0},
            {"type": "audio_started", "marks": "ok", "time": 3.0, "clock": 0.0},
            {"type": "marks", "id": "never", "marks": short},
            {"type": "interrupt", "after": "ok"}]
    events, err, code = serve(run, reqs)
    errors = {e["request"]: e["message"] for e in of(events, "error")}
    check("bad marks: the session goes on (exit 0), 7 errors", code == 0 and sorted(errors) == [1, 2, 3, 4, 5, 6, 11], errors)
    says = {1: "before the previous one's", 2: 'unknown Polly viseme "Q"', 3: "line 2:27: error: expected ',' or '}'",
            4: 'no "time"', 5: 'needs an "id"', 6: "no marks request with the id", 11: "started already"}
    for n, text in says.items():
        check("bad marks: request %d says %r" % (n, text), n in errors and text in errors[n] and
              re.match(r"request %d: line \d+:\d+: error: " % n, errors[n]), errors.get(n))
    check("good marks among them play", len(of(events, "ended", "ok")) == 1 and len(of(events, "word", "ok")) == 2)
    w = of(events, "warning")
    check("a late audio_started: a warning, the lips join later, the marks play",
          len(w) == 1 and "into them" in w[0]["message"] and len(of(events, "ended", "late")) == 1, w)
    check("marks never started: an interrupt drops them", len(of(events, "interrupted", "never")) == 1)


def check_docs(run, check, tmp, doc):
    """Every ```json request block of docs/live.md runs without an error event
    (replayed, its lines 0.2 s apart: the session as live, without waiting for the clock)."""
    blocks = re.findall(r"^```json request\n(.*?)^```", mien_cli.read_text(doc), re.S | re.M)
    check("docs/live.md has request examples", len(blocks) >= 5, len(blocks))
    kinds = set()
    for i, block in enumerate(blocks):
        reqs = [json.loads(line) for line in block.splitlines() if line.strip()]
        kinds.update(r["type"] for r in reqs)
        events, _, code, err = replay(run, tmp, "doc-%d" % i, [(20 * k, r) for k, r in enumerate(reqs)])
        check("docs example %d (%s) runs without errors" % (i, ", ".join(r["type"] for r in reqs)),
              code == 0 and not of(events, "error"), of(events, "error")[:2] or err[-200:])
        started = [r["marks"] for r in reqs if r["type"] == "audio_started"]
        if started:
            check("docs example %d: its marks play (ended)" % i, all(len(of(events, "ended", m)) == 1 for m in started), events[-3:])
    check("every request kind has an example",
          kinds >= {"say", "markup", "look", "interrupt", "state", "marks", "audio_started"}, kinds)


def check_clients(run, check, doc):
    """examples/live/say.py (stdlib only) drives the server and prints its events."""
    say = os.path.join(os.path.dirname(os.path.abspath(doc)), "..", "examples", "live", "say.py")
    if run.emulated:
        print("note  examples/live/say.py not run under an emulator")
        return
    r = subprocess.run([sys.executable, say, "Hello there.", "--emotion", "happiness=0.7", "--mien", run.argv[-1]],
                       capture_output=True, text=True, timeout=120)
    events = [json.loads(x) for x in r.stdout.splitlines() if x.startswith("{")]
    check("examples/live/say.py: accepted, words, ended",
          r.returncode == 0 and of(events, "accepted") and len(of(events, "word")) == 2 and of(events, "ended"),
          r.stdout[-300:] + r.stderr[-300:])


class Buffered(mien_cli.Checks):
    """A group's checks, printed when the group is done (groups run at once)."""

    def __init__(self):
        super().__init__()
        self.lines = []

    def __call__(self, name, cond, detail=""):
        self.lines.append(("ok    " + name) if cond else ("FAIL  " + name + (": " + str(detail) if detail != "" else "")))
        if cond:
            self.passed += 1
        else:
            self.failed.append(name)
        return bool(cond)


def main():
    args = mien_cli.arguments("doc")
    run = mien_cli.Mien(args)
    with tempfile.TemporaryDirectory() as tmp:
        # The live sessions wait for the clock (their speech plays in real
        # time), so they run side by side; the replays need no clock.
        groups = [lambda c: check_kinds(run, c, tmp),
                  lambda c: check_bad_requests(run, c),
                  lambda c: check_interrupt_and_replay(run, c, tmp),
                  lambda c: check_behind_and_replay(run, c, tmp),
                  lambda c: check_clients(run, c, args.doc),
                  lambda c: (check_barge_in(run, c, tmp), check_bad_requests_leave_the_face(run, c, tmp),
                             check_docs(run, c, tmp, args.doc)),
                  lambda c: (check_marks(run, c, tmp), check_bad_marks(run, c))]
        checks = [Buffered() for _ in groups]
        def guarded(group, c):  # a group that raises is a failure, not a shorter list
            try:
                group(c)
            except Exception as e:  # noqa: BLE001
                c("group ran to its end", False, "%s: %s" % (type(e).__name__, e))

        threads = [threading.Thread(target=guarded, args=(g, c)) for g, c in zip(groups, checks)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    total = mien_cli.Checks()
    for c in checks:
        print("\n".join(c.lines))
        total.passed += c.passed
        total.failed += c.failed
    # A group that raised has fewer checks: the count below says so.
    return total.report() if sum(len(c.lines) for c in checks) >= 60 else (print("a group stopped early") or 1)


if __name__ == "__main__":
    sys.exit(main())
