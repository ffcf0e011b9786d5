#!/usr/bin/env python3
"""`mien serve --realtime auto|on|off`: what the OS granted, in the state
event and the closing summary; the threads as /proc shows them (the tick
thread alone SCHED_FIFO, the session's at their nice); the state's tick0_ns
against the client's steady clock. Prints 'N passed, N failed'."""
import json
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
import mien_cli  # noqa: E402
from live_client import summary  # noqa: E402
from test_serve import of, serve  # noqa: E402


def running_threads(run):
    """(policy, rt_priority, nice) of each thread of a live `mien serve
    --realtime auto`, read from /proc once its state event is out (the tick
    thread runs by then); and that state event, with the steady clock's ns
    before the server started and after the event was read."""
    before = time.monotonic_ns()
    p = run.popen("serve", "--headless", "--stdio", "--no-audio", "--realtime", "auto", stdin=-1, stdout=-1)
    for _ in range(200):  # until the output has shown tick 0 (0 before it)
        p.stdin.write(b'{"type":"state","id":"s"}\n')
        p.stdin.flush()
        state = json.loads(p.stdout.readline())
        if state.get("tick0_ns"):
            break
        time.sleep(0.05)
    after = time.monotonic_ns()
    threads = []
    for tid in sorted(os.listdir("/proc/%d/task" % p.pid)):
        with open("/proc/%d/task/%s/stat" % (p.pid, tid)) as f:
            rest = f.read().rsplit(")", 1)[1].split()  # the fields after comm, from field 3 (state) on
        threads.append((int(rest[38]), int(rest[37]), int(rest[16])))  # policy (41), rt_priority (40), nice (19)
    p.communicate(timeout=120)
    return threads, (before, state, after)


def check_realtime(run, check):
    """--realtime: the summary and the state event say what the OS granted;
    auto never fails (refused: one note on stderr, and the note in both),
    off asks for nothing, a value other than auto|on|off is exit 2."""
    state = [{"type": "state", "id": "s"}]
    events, err, code = serve(run, state, "--no-audio", "--realtime", "auto")
    rt = summary(err).get("realtime", {})
    st = (of(events, "state", "s") or [{}])[0].get("realtime")
    granted = rt.get("scheduling") == "SCHED_FIFO" and rt.get("memory_locked") is True and "note" not in rt
    refused = "note" in rt and err.count("mien serve: note: not real-time: ") == 1
    check("--realtime auto: exit 0, granted (SCHED_FIFO 20, memory locked) or one note",
          code == 0 and rt.get("mode") == "auto" and (granted or refused) and st == rt and
          (not granted or rt.get("tick_priority") == 20), (rt, st, err[-300:]))
    threads, (before, st, after) = running_threads(run)
    check("state's tick0_ns: when the output showed tick 0, on the client's steady clock (CLOCK_MONOTONIC)",
          st.get("event") == "state" and before < st.get("tick0_ns", 0) < after, (before, st, after))
    if granted:
        fifo = [t[:2] for t in threads if t[0] != 0]  # its nice (inherited) does not apply to SCHED_FIFO
        # Under an emulator (qemu-user) the process has threads of the emulator's own, at nice 0.
        niced = [t for t in threads if t == (0, 0, rt.get("session_nice"))]
        others = [t for t in threads if t[0] == 0]
        check("--realtime auto granted: the tick thread alone SCHED_FIFO 20, the others SCHED_OTHER at the "
              "session's nice (a flood keeps them busy: real-time they would starve the machine)",
              fifo == [(1, 20)] and len(niced) >= 2 and (run.emulated or niced == others), (threads, rt))
    events, err, code = serve(run, state, "--no-audio", "--realtime", "off")
    rt = summary(err).get("realtime", {})
    check("--realtime off: SCHED_OTHER, no note", code == 0 and rt == {
        "mode": "off", "scheduling": "SCHED_OTHER", "tick_priority": 0, "session_nice": 0, "memory_locked": False} and
        "not real-time" not in err, (rt, err[-300:]))
    r = run("serve", "--headless", "--realtime", "always", text=True)
    check("--realtime always: exit 2 naming the option", r.returncode == 2 and "--realtime" in r.stderr, r.stderr[-300:])


def main():
    run = mien_cli.Mien(mien_cli.arguments())
    checks = mien_cli.Checks()
    check_realtime(run, checks)
    return checks.report()


if __name__ == "__main__":
    sys.exit(main())
