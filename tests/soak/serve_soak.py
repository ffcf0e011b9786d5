#!/usr/bin/env python3
"""A soak of `mien serve --listen` (docs/live.md, docs/reliability.md):
for SECONDS, clients over TCP and WebSocket send random requests (say,
markup, look, interrupt, state, subscribe, bad ones) and come and go, while
one subscriber reads frames. Checks at the end: the server is alive and
answers, every client's requests were answered, no item or cancel reached
the tick side late, no more than --allow-refused were refused, and the server's memory (VmRSS) did
not grow from the first quarter of the run to its end by more than --rss-growth MB.

    tests/soak/serve_soak.py --mien build/host/bin/mien [--seconds 600] [--seed N]
    scripts/soak --serve [SECONDS]                  (the 10-minute run: 600)
"""
import argparse
import json
import os
import random
import re
import socket
import sys
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from live_client import TIMEOUT, Server, Tcp, Ws  # noqa: E402

WORDS = "hello there how are you today I think that is a fine idea let us see what happens next".split()
TAGS = ['<BLINK time="0.1"/>',
        '<CONVSIGNAL time="0" duration="0.6" type="brow_raise"/>',
        '<HEAD type="nod" time="0" duration="0.5"/>',
        '<EMOTIONDISPLAY time="0" duration="1" happiness="0.6"/>',
        '<EMOTIONDISPLAY time="0" duration="0.8" surprise="0.5"/>']
BAD = [b"not json", b'{"type":"sya"}', b'{"type":"look","yaw":7}', b'{"type":"say","text":"\xff"}',
       b'{"type":"say","txet":"x","text":"Ok."}', b"[1]"]
INVALID_UTF8 = BAD[3]  # over WebSocket it fails the connection (RFC 6455), so only over TCP


class Runner:
    def __init__(self, mien):
        self.argv = [mien]
        self.emulated = False

    def popen(self, *args, **kwargs):
        import subprocess
        kwargs.setdefault("stderr", subprocess.PIPE)
        return subprocess.Popen(self.argv + [str(a) for a in args], **kwargs)


def request(rng, n):
    k = rng.random()
    if k < 0.3:
        r = {"type": "say", "text": " ".join(rng.choice(WORDS) for _ in range(rng.randint(1, 6))) + "."}
        if rng.random() < 0.3:
            r["emotion"] = {rng.choice(["happiness", "sadness", "surprise"]): round(rng.random(), 2)}
        return r
    if k < 0.55:
        return {"type": "markup", "markup": rng.choice(TAGS)}
    if k < 0.7:
        return {"type": "look", "yaw": round(rng.uniform(-0.8, 0.8), 2), "pitch": round(rng.uniform(-0.5, 0.5), 2)}
    if k < 0.78:
        return {"type": "interrupt", "release_emotions": rng.random() < 0.5}
    if k < 0.9:
        return rng.choice(BAD)
    return {"type": "state"}


def client(port, seed, until, stats, lock):
    """Connects (TCP or WebSocket), sends 1..40 requests, checks the last is answered, leaves; again until `until`."""
    rng = random.Random(seed)
    while time.time() < until:
        c = (Ws if rng.random() < 0.4 else Tcp)(port)
        if getattr(c, "handshake", True) is False:
            with lock:
                stats["failed"].append("websocket handshake")
            return
        n = rng.randint(1, 40)
        sent = []
        for i in range(n):
            r = request(rng, i)
            if r == INVALID_UTF8 and isinstance(c, Ws):
                r = {"type": "state"}
            sent.append(r)
            c.send(r)
            time.sleep(rng.uniform(0, 0.08))
        mark = "m%d-%d" % (seed, stats["rounds"])
        c.send({"type": "state", "id": mark})
        _, e = c.until(lambda e: e.get("id") == mark)
        with lock:
            stats["rounds"] += 1
            stats["requests"] += n + 1
            if e is None:
                stats["failed"].append("no answer to %s (%s, after %s)" % (mark, type(c).__name__, sent[-3:]))
        c.close()


def rss_kb(pid):
    with open("/proc/%d/status" % pid) as f:
        return int(re.search(r"VmRSS:\s+(\d+)", f.read()).group(1))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mien", required=True)
    ap.add_argument("--seconds", type=float, default=600)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--clients", type=int, default=4)
    ap.add_argument("--rss-growth", type=float, default=16, help="MB allowed from the first quarter to the end")
    ap.add_argument("--serve-arg", dest="serve_args", action="append", default=[], help="an option passed to mien serve")
    ap.add_argument("--allow-refused", type=int, default=0,
                    help="items the source may refuse (docs/live.md, 'Not yet': an interrupt placed on a stale head)")
    a = ap.parse_args()
    server = Server(Runner(a.mien), *a.serve_args)
    if server.port is None:
        print("FAILED: the server did not listen: %s" % server.first)
        return 1
    start = time.time()
    until = start + a.seconds
    stats = {"rounds": 0, "requests": 0, "failed": []}
    lock = threading.Lock()
    threads = [threading.Thread(target=client, args=(server.port, a.seed * 100 + i, until, stats, lock))
               for i in range(a.clients)]
    sub = Tcp(server.port)
    sub.send({"type": "subscribe", "id": "soak", "rate": 100, "format": "arkit"})
    frames = {"n": 0}

    def read_frames():
        while True:
            try:
                e = sub.event()
            except OSError:  # reset by the server's end
                return
            if e is None:
                return
            frames["n"] += e.get("event") == "frame"

    reader = threading.Thread(target=read_frames, daemon=True)
    reader.start()
    for t in threads:
        t.start()
    time.sleep(min(a.seconds / 4, 60))
    rss_early = rss_kb(server.p.pid)
    last_report = time.time()
    while any(t.is_alive() for t in threads):
        time.sleep(1)
        if time.time() - last_report >= 60:
            last_report = time.time()
            print("soak: %.0f s, %d requests, %d frames, VmRSS %d kB" %
                  (time.time() - start, stats["requests"], frames["n"], rss_kb(server.p.pid)), flush=True)
    for t in threads:
        t.join()
    rss_end = rss_kb(server.p.pid)
    check = Tcp(server.port)
    check.send({"type": "state", "id": "end"})
    _, st = check.until(lambda e: e.get("id") == "end")
    check.close()
    # The frame reader ends on the shut-down socket's end of data; closing
    # it under the blocked recv would raise OSError in that thread instead.
    sub.s.shutdown(socket.SHUT_RDWR)
    reader.join(TIMEOUT)
    sub.close()
    code, err = server.stop()
    m = re.search(r"mien serve: (\{.*\})", err)
    summary = json.loads(m.group(1)) if m else {}
    failures = list(stats["failed"])
    if st is None:
        failures.append("the server did not answer at the end")
    if code != 0 or not summary:
        failures.append("exit %s, stderr %s" % (code, err[-300:]))
    for k in ("late_movements", "late_segments", "late_cancels", "late_cuts"):
        if summary.get(k, 0) != 0:
            failures.append("%s = %s" % (k, summary[k]))
    if summary.get("refused_items", 0) > a.allow_refused:
        failures.append("refused_items = %s" % summary["refused_items"])
    growth = (rss_end - rss_early) / 1024
    if growth > a.rss_growth:
        failures.append("VmRSS grew by %.1f MB (%d -> %d kB)" % (growth, rss_early, rss_end))
    print("soak: %.0f s, %d rounds, %d requests, %d frames read, VmRSS %d -> %d kB, summary %s" %
          (time.time() - start, stats["rounds"], stats["requests"], frames["n"], rss_early, rss_end, json.dumps(summary)))
    if failures:
        print("FAILED seed %d: %s" % (a.seed, "; ".join(failures[:5])))
        return 1
    print("soak: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
