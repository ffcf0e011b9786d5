#!/usr/bin/env python3
"""`mien serve --listen`: clients over TCP (NDJSON) and WebSocket (a
handshake and framing written here with the standard library, RFC 6455),
the same requests and events as stdio; bad input (invalid UTF-8, an unknown
field, a line or message over 1 MB, a flood of 10,000) answered without
losing the session; a slow reader's events dropped and counted; 100
connect/disconnect cycles; the token; the 9th client refused; and
`subscribe` (parameters and ARKit weights), its frames checked against the
CSV through --replay (no wall clock). Prints 'N passed, N failed'."""
import csv
import json
import os
import re
import socket
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
import mien_cli  # noqa: E402
from live_client import TIMEOUT, Server, Tcp, Ws  # noqa: E402


def of(events, kind, rid=None):
    return [e for e in events if e.get("event") == kind and (rid is None or e.get("id") == rid)]


def check_tcp(server, check):
    c = Tcp(server.port)
    c.send({"type": "say", "id": "a", "text": "Hello there."}, {"type": "state", "id": "s"})
    events, last = c.until(lambda e: e.get("event") == "ended" and e.get("id") == "a")
    check("tcp: say: accepted, started, two words, ended", last is not None and len(of(events, "accepted", "a")) == 1
          and len(of(events, "started", "a")) == 1 and [w["text"] for w in of(events, "word", "a")] == ["Hello", "there"],
          events[-6:])
    st = of(events, "state", "s")
    check("tcp: state with the clients connected and the dropped counts",
          st and st[0].get("clients") == 1 and st[0].get("events_dropped") == 0 and "frames_dropped" in st[0], st)

    bad = [b'{"type":"say","text":"\xff"}', b'{"type":"say","txet":"x","text":"Ok."}', b"not json",
           b'{"type":"say","text":"' + b"a" * (1 << 20) + b'"}', b"x" * ((1 << 20) + 5000)]
    c.send(*bad)
    c.send({"type": "state", "id": "after-bad"})
    events, last = c.until(lambda e: e.get("id") == "after-bad")
    errors = [e["message"] for e in of(events, "error")]
    check("tcp: bad requests: an error each, CLI wording, then the session answers",
          last is not None and len(errors) == 4 and all(re.match(r"request \d+: line 1:\d+: error: ", m) for m in errors),
          errors)
    check("tcp: invalid UTF-8 refused", any("UTF-8" in m for m in errors), errors)
    check("tcp: over 1 MB refused (a request, and a line without its newline)",
          sum("1048576" in m for m in errors) == 2, errors)
    w = of(events, "warning")
    check("tcp: unknown field: a warning with a suggestion", len(w) == 1 and "did you mean 'text'" in w[0]["message"], w)

    n = 10000
    counted = {"errors": 0}
    done = threading.Event()

    def reader():
        while True:
            e = c.event()
            if e is None or e.get("id") == "after-flood":
                break
            counted["errors"] += e.get("event") == "error"
        done.set()

    t = threading.Thread(target=reader)
    t.start()
    c.s.sendall(b'{"type":"nope"}\n' * n + b'{"type":"state","id":"after-flood"}\n')
    t.join(TIMEOUT * 2)
    check("tcp: a flood of %d bad requests: %d errors, then the session answers" % (n, n),
          done.is_set() and counted["errors"] == n, counted)
    c.close()


def check_ws(server, check):
    w = Ws(server.port)
    check("websocket: the handshake (101, Sec-WebSocket-Accept)", w.handshake, w.head[:200])
    if not w.handshake:
        return
    w.send({"type": "say", "id": "w", "text": "Hi."}, b'{"type":"sya"}', {"type": "state", "id": "s"})
    events, last = w.until(lambda e: e.get("event") == "ended" and e.get("id") == "w")
    check("websocket: say: accepted, started, ended, one event a message",
          last is not None and of(events, "accepted", "w") and of(events, "started", "w"), events[-5:])
    check("websocket: a bad request gets its error, did you mean",
          any("did you mean 'say'" in e["message"] for e in of(events, "error")), of(events, "error"))
    check("websocket: state", len(of(events, "state", "s")) == 1)
    w.send(b'{"type":"say","text":"' + b"a" * ((1 << 20) + 10) + b'"}', {"type": "state", "id": "after-big"})
    events, last = w.until(lambda e: e.get("id") == "after-big")
    check("websocket: a message over 1 MB refused, the connection goes on",
          last is not None and any("1048576" in e.get("message", "") for e in of(events, "error")), events)
    w.send({"type": "subscribe", "id": "f", "rate": 20})
    frames = []
    while len(frames) < 5:
        e = w.event()
        if e is None:
            break
        if e.get("event") == "frame":
            frames.append(e)
    ticks = [f["tick"] for f in frames]
    check("websocket: subscribe at 20/s: a frame every 5 ticks, the 40 parameters",
          len(frames) == 5 and all(b - a == 5 for a, b in zip(ticks, ticks[1:])) and len(frames[0]["values"]) == 40,
          ticks)
    w.close()


def check_slow_reader(server, check):
    """A client that stops reading: its frames and events are dropped and counted; the session goes on."""
    slow = Tcp(server.port, rcvbuf=4096)
    slow.send({"type": "subscribe", "id": "f", "rate": 100})
    # ~13 MB of answers, unread: more than the server's queue (1 MB) and the sockets' buffers hold.
    slow.send(*([b'{"type":"state"}'] * 40000))
    other = Tcp(server.port)
    # Not a speed test: the other client is answered while the slow one's
    # requests are taken, and asks until all of them have been (60 s at most).
    st, polls = None, 0
    while polls < 300:
        other.send({"type": "state", "id": "s%d" % polls})
        _, st = other.until(lambda e, k=polls: e.get("id") == "s%d" % k)
        if st is None or st["requests"] >= 40001:
            break
        polls += 1
        time.sleep(0.2)
    check("slow reader: another client is answered meanwhile, the slow one's 40,000 requests taken",
          st is not None and st["requests"] >= 40001, st)
    slow.send({"type": "subscribe", "rate": 0})
    deadline, drained = time.time() + 2, slow.buf
    while time.time() < deadline:  # drains what was queued
        slow.s.settimeout(0.5)
        try:
            d = slow.s.recv(1 << 20)
        except socket.timeout:
            break
        if not d:
            break
        drained += d
    slow.s.settimeout(TIMEOUT)
    # Keep the unfinished last line: the drain can stop inside one, and its
    # rest arrives with the next read.
    slow.buf = drained[drained.rfind(b"\n") + 1:]
    slow.send({"type": "state", "id": "slow-state"})
    _, st = slow.until(lambda e: e.get("id") == "slow-state")
    check("slow reader: its dropped events are counted (%s)" % (st or {}).get("events_dropped"),
          st is not None and st["events_dropped"] > 0, st)
    slow.close()
    other.close()


def check_cycles(server, check):
    ok = 0
    for i in range(100):
        c = Tcp(server.port)
        if i % 2:
            c.send({"type": "state", "id": i})
            _, e = c.until(lambda e: e.get("id") == i)
            ok += e is not None
        else:
            ok += 1  # connects and leaves without a word
        c.close()
    check("100 connect/disconnect cycles", ok == 100, ok)
    c = Tcp(server.port)
    for _ in range(50):  # a close is seen by the server soon, not at once
        c.send({"type": "state", "id": "count"})
        _, e = c.until(lambda e: e.get("id") == "count")
        if e is None or e["clients"] == 1:
            break
        time.sleep(0.1)
    check("after the cycles: one client left (the others' slots freed)", e is not None and e["clients"] == 1, e)
    c.close()


def check_ninth(server, check):
    clients = []
    for i in range(8):
        c = Tcp(server.port)
        c.send({"type": "state", "id": i})
        c.until(lambda e: e.get("id") == i)
        clients.append(c)
    ninth = Tcp(server.port)
    e = ninth.event()
    check("the 9th client: one error, then closed", e is not None and e.get("event") == "error"
          and "at most 8" in e["message"] and ninth.event() is None, e)
    ninth.close()
    clients.pop().close()
    again = None
    for _ in range(50):
        c = Tcp(server.port)
        c.send({"type": "state", "id": "again"})
        _, again = c.until(lambda e: e.get("id") == "again" or e.get("event") == "error")
        c.close()
        if again is not None and again.get("event") == "state":
            break
        time.sleep(0.1)
    check("a client leaves: the next one is taken", again is not None and again.get("event") == "state", again)
    for c in clients:
        c.close()


def check_token(run, check, tmp):
    r = run("serve", "--headless", "--listen", "0.0.0.0:0", text=True)
    check("--listen off loopback without --token: exit 2", r.returncode == 2 and "--token" in r.stderr, r.stderr)
    short = mien_cli.write(os.path.join(tmp, "short"), "abc\n")
    r = run("serve", "--headless", "--listen", "127.0.0.1:0", "--token", short, text=True)
    check("a short token: exit 2, FILE:1:1", r.returncode == 2 and r.stderr.startswith(short + ":1:1: error:"), r.stderr)
    r = run("serve", "--headless", "--listen", "127.0.0.1", text=True)
    check("--listen without a port: exit 2", r.returncode == 2 and "ADDRESS:PORT" in r.stderr, r.stderr)
    token = "s3cret-token-0123456789"
    path = mien_cli.write(os.path.join(tmp, "token"), token + "\n")
    server = Server(run, "--token", path)
    check("token server listens", server.port is not None, server.first)
    if server.port is None:
        server.stop()
        return
    c = Tcp(server.port)
    c.send({"type": "state", "id": "no-token"})
    e = c.event()
    check("no token: one error, then closed", e is not None and e.get("event") == "error" and "token" in e["message"]
          and c.event() is None, e)
    c = Tcp(server.port)
    c.send(b"wrong-token-0123456789", {"type": "state"})
    e = c.event()
    check("a wrong token: refused", e is not None and e.get("event") == "error" and c.event() is None, e)
    c = Tcp(server.port)
    c.send(token.encode(), {"type": "state", "id": "in"})
    _, e = c.until(lambda e: e.get("id") == "in")
    check("the token, then requests", e is not None and e.get("event") == "state", e)
    c.close()
    w = Ws(server.port)
    w.send(token.encode(), {"type": "state", "id": "ws-in"})
    _, e = w.until(lambda e: e.get("id") == "ws-in")
    check("websocket: the token as the first message", w.handshake and e is not None, e)
    w.close()
    code, err = server.stop()
    check("token server: SIGTERM ends it (exit 0)", code == 0, err[-300:])


def check_subscribe_replay(run, check, tmp):
    """Frames of a subscribe through --replay: every 2nd tick at 50/s, equal to the CSV's; ARKit's 52 weights."""
    lines = [(0, {"type": "subscribe", "id": "p", "rate": 50}),
             (0, {"type": "say", "id": "a", "text": "Hello there."})]
    rec = mien_cli.write(os.path.join(tmp, "sub.ndjson"),
                         "".join(json.dumps({"tick": t, "line": json.dumps(x)}) + "\n" for t, x in lines))
    out = os.path.join(tmp, "sub.csv")
    r = run("serve", "--headless", "--replay", rec, "--frames", out, text=True)
    events = [json.loads(x) for x in r.stdout.splitlines()]
    frames = of(events, "frame", "p")
    with open(out) as f:
        rows = list(csv.reader(f))
    header, body = rows[0], {int(x[0]): x for x in rows[1:]}
    ticks = [f["tick"] for f in frames]
    check("subscribe (replay): a frame every 2nd tick", r.returncode == 0 and ticks and
          all(b - a == 2 for a, b in zip(ticks, ticks[1:])) and len(ticks) >= len(body) // 2 - 1, (r.stderr[-300:], ticks[:5]))
    worst = max((abs(f["values"][name] - float(body[f["tick"]][i])) for f in frames if f["tick"] in body
                 for i, name in enumerate(header) if i >= 2), default=1)
    check("subscribe: its parameters are the frames' (worst %.5f)" % worst, worst <= 1e-4 + 1e-6)
    moving = [f for f in frames if f["values"].get("masseter", 0) > 0.05]
    check("subscribe: the jaw moves while speaking", len(moving) > 0)

    lines[0] = (0, {"type": "subscribe", "id": "k", "rate": 100, "format": "arkit"})
    rec = mien_cli.write(os.path.join(tmp, "arkit.ndjson"),
                         "".join(json.dumps({"tick": t, "line": json.dumps(x)}) + "\n" for t, x in lines))
    r = run("serve", "--headless", "--replay", rec, text=True)
    frames = of([json.loads(x) for x in r.stdout.splitlines()], "frame", "k")
    check("subscribe arkit: 52 weights in [0, 1], head and eye angles", frames and all(
        len(f["weights"]) == 52 and all(0 <= v <= 1 for v in f["weights"].values()) and len(f["head"]) == 3
        for f in frames), frames[:1])
    check("subscribe arkit: jawOpen moves while speaking", any(f["weights"]["jawOpen"] > 0.05 for f in frames))
    bad = mien_cli.write(os.path.join(tmp, "badsub.ndjson"), json.dumps(
        {"tick": 0, "line": json.dumps({"type": "subscribe", "format": "arkti"})}) + "\n")
    r = run("serve", "--headless", "--replay", bad, text=True)
    errs = [e["message"] for e in of([json.loads(x) for x in r.stdout.splitlines()], "error")]
    check("subscribe: an unknown format, did you mean 'arkit'", len(errs) == 1 and "did you mean 'arkit'" in errs[0], errs)


def check_say_client(server, check):
    """examples/live/say.py --connect: the say over TCP, its events printed."""
    say = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "examples", "live", "say.py")
    r = subprocess.run([sys.executable, say, "Hello there.", "--connect", "127.0.0.1:%d" % server.port],
                       capture_output=True, text=True, timeout=TIMEOUT)
    events = [json.loads(x) for x in r.stdout.splitlines() if x.startswith("{")]
    check("examples/live/say.py --connect: accepted, two words, ended",
          r.returncode == 0 and of(events, "accepted") and len(of(events, "word")) == 2 and of(events, "ended"),
          r.stdout[-300:] + r.stderr[-300:])


def check_capacity(run, check, tmp):
    """Bursts the engine cannot hold are the requests' errors, never items the source drops (--replay: no wall clock)."""
    lines, t = [], 0
    for i in range(20):
        lines.append((t, {"type": "markup", "markup": '<EMOTIONDISPLAY time="0" duration="1" happiness="0.6"/>'}))
        lines.append((t + 1, {"type": "interrupt"}))
        t += 2
    lines.append((t, {"type": "state", "id": "s"}))
    rec = mien_cli.write(os.path.join(tmp, "burst.ndjson"),
                         "".join(json.dumps({"tick": a, "line": json.dumps(x)}) + "\n" for a, x in lines))
    r = run("serve", "--headless", "--replay", rec, text=True)
    events = [json.loads(x) for x in r.stdout.splitlines()]
    errors = [e["message"] for e in of(events, "error")]
    st = of(events, "state", "s")
    check("a burst on one channel: errors naming the engine's slots, none refused by the source",
          r.returncode == 0 and errors and all("would hold more than 5 movements" in m for m in errors)
          and st and st[0]["refused_items"] == 0, (errors[:2], st))


def main():
    args = mien_cli.arguments()
    run = mien_cli.Mien(args)
    check = mien_cli.Checks()
    with tempfile.TemporaryDirectory() as tmp:
        check_subscribe_replay(run, check, tmp)
        check_capacity(run, check, tmp)
        # Not real-time: this server takes a flood and 40,000 requests from a
        # slow reader, and with --realtime auto (as root) its session thread,
        # SCHED_FIFO, then kept this client (SCHED_OTHER) off both cores
        # under ASan until its socket timed out. The protocol is what is
        # checked here; cli.serve runs real-time.
        server = Server(run, "--realtime", "off")
        check("listens on 127.0.0.1, port printed", server.port is not None, server.first)
        if server.port is not None:
            for part in (check_tcp, check_ws, check_slow_reader, check_cycles, check_ninth, check_say_client):
                part(server, check)
        code, err = server.stop()
        check("SIGTERM: the server ends (exit 0) with its summary", code == 0 and "mien serve: {" in err, err[-300:])
        check_token(run, check, tmp)
    return check.report()


if __name__ == "__main__":
    sys.exit(main())
