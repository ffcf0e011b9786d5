"""Clients of `mien serve --listen` for the tests and the soak: the server
started on a free port, an NDJSON-over-TCP client and a WebSocket client
(the RFC 6455 handshake and framing with the standard library); and
`replay`, a hand-written recording played through `mien serve --replay`."""
import base64
import csv
import hashlib
import json
import os
import re
import signal
import socket
import struct

TIMEOUT = 60  # s: a generous bound for a loaded machine; nothing here measures speed


class Server:
    def __init__(self, run, *extra):
        self.p = run.popen("serve", "--headless", "--listen", "127.0.0.1:0", *extra, stdout=-1)
        # Up to the line naming the port (a sound library may print first;
        # the output ends at exit).
        self.first, self.port = "", None
        for line in iter(self.p.stderr.readline, b""):
            self.first += line.decode(errors="replace")
            m = re.search(r"listening on 127\.0\.0\.1:(\d+)", self.first)
            if m:
                self.port = int(m.group(1))
                break

    def stop(self):
        self.p.send_signal(signal.SIGTERM)
        try:
            _, err = self.p.communicate(timeout=TIMEOUT)
        except Exception:
            self.p.kill()
            _, err = self.p.communicate()
        return self.p.returncode, err.decode(errors="replace")


class Tcp:
    def __init__(self, port, rcvbuf=None):
        self.s = socket.socket()
        if rcvbuf:
            self.s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, rcvbuf)
        self.s.connect(("127.0.0.1", port))
        self.s.settimeout(TIMEOUT)
        self.buf = b""

    def send(self, *requests):
        self.s.sendall(b"".join((r if isinstance(r, bytes) else json.dumps(r).encode()) + b"\n" for r in requests))

    def event(self):
        """The next event, or None at the end of the connection."""
        while b"\n" not in self.buf:
            d = self.s.recv(65536)
            if not d:
                return None
            self.buf += d
        line, self.buf = self.buf.split(b"\n", 1)
        return json.loads(line)

    def until(self, pred):
        seen = []
        while True:
            e = self.event()
            if e is None:
                return seen, None
            seen.append(e)
            if pred(e):
                return seen, e

    def close(self):
        self.s.close()


class Ws(Tcp):
    """A WebSocket client: masked frames out, unmasked frames in."""

    def __init__(self, port):
        super().__init__(port)
        key = base64.b64encode(os.urandom(16)).decode()
        self.s.sendall(("GET /live HTTP/1.1\r\nHost: 127.0.0.1:%d\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                        "Sec-WebSocket-Key: %s\r\nSec-WebSocket-Version: 13\r\n\r\n" % (port, key)).encode())
        while b"\r\n\r\n" not in self.buf:
            d = self.s.recv(4096)
            if not d:
                break
            self.buf += d
        head, _, self.buf = self.buf.partition(b"\r\n\r\n")
        want = base64.b64encode(hashlib.sha1((key + "258EAFA5-E914-47DA-95CA-C5AB0DC85B11").encode()).digest())
        self.handshake = head.startswith(b"HTTP/1.1 101") and want in head
        self.head = head

    def send_frame(self, payload, opcode=1):
        mask = os.urandom(4)
        n = len(payload)
        head = bytes([0x80 | opcode])
        if n < 126:
            head += bytes([0x80 | n])
        elif n < 65536:
            head += bytes([0x80 | 126]) + struct.pack(">H", n)
        else:
            head += bytes([0x80 | 127]) + struct.pack(">Q", n)
        self.s.sendall(head + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(payload)))

    def send(self, *requests):
        for r in requests:
            self.send_frame(r if isinstance(r, bytes) else json.dumps(r).encode())

    def _need(self, n):
        while len(self.buf) < n:
            d = self.s.recv(65536)
            if not d:
                return False
            self.buf += d
        return True

    def event(self):
        while True:
            if not self._need(2):
                return None
            opcode, n = self.buf[0] & 0x0F, self.buf[1] & 0x7F
            at = 2
            if n == 126:
                if not self._need(4):
                    return None
                n, at = struct.unpack(">H", self.buf[2:4])[0], 4
            elif n == 127:
                if not self._need(10):
                    return None
                n, at = struct.unpack(">Q", self.buf[2:10])[0], 10
            if not self._need(at + n):
                return None
            payload, self.buf = self.buf[at:at + n], self.buf[at + n:]
            if opcode == 8:
                return None
            if opcode == 1:
                return json.loads(payload)


def summary(stderr):
    """The summary line `mien serve` writes to stderr at its end, as a dict."""
    m = re.search(r"mien serve: (\{.*\})", stderr)
    return json.loads(m.group(1)) if m else {}


def kept_every_deadline(s):
    """A live run whose frames its replay must equal: no frame repeated or
    late, no item or cancel too late for the tick thread (docs/live.md)."""
    pace = s.get("pace", {})
    return bool(s) and pace.get("repeated_frames") == 0 and pace.get("late_frames") == 0 and \
        all(s.get(k) == 0 for k in ("late_movements", "late_segments", "late_cancels", "late_cuts"))


def lip_columns(header):
    """The columns of a frames CSV header that the lips move."""
    names = ("jaw", "orbicularis_oris", "masseter", "mentalis", "depressor_labii", "levator_labii", "risorius",
             "buccinator", "lips")
    return [i for i, h in enumerate(header) if any(n in h for n in names)]


def frames(path):
    """A `mien frames` CSV: (header, rows of floats)."""
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(v) for v in r] for r in rows[1:]]


def replay(run, tmp, name, lines, *flags, idle_until=None, hz=100):
    """A hand-written recording: (tick, request) lines, and the idle life
    planned every half second up to idle_until as a live run records it.
    Returns (events, frames (header, rows), exit, stderr)."""
    items = [(t, 1, json.dumps({"tick": t, "line": json.dumps(r)})) for t, r in lines]
    if idle_until is not None:
        items += [(t, 0, json.dumps({"tick": t, "idle": True})) for t in range(0, idle_until, hz // 2)]
        items.append((idle_until, 2, json.dumps({"end": idle_until})))
    rec = os.path.join(tmp, name + ".ndjson")
    with open(rec, "w") as f:
        f.write("".join(x[2] + "\n" for x in sorted(items)))
    out = os.path.join(tmp, name + ".csv")
    r = run("serve", "--headless", *flags, "--replay", rec, "--frames", out, text=True)
    events = [json.loads(x) for x in r.stdout.splitlines() if x.strip()]
    return events, frames(out) if r.returncode == 0 else ([], []), r.returncode, r.stderr


def check_replays(run, check, tmp, label, record, events, err, live_frames):
    """A live run's recording replayed twice: the same frames both times, the
    same events as the live run (but `state`), and, where the live run kept
    every deadline, its frames. Returns the first replay's frames file."""
    a, b = (os.path.join(tmp, "%s_replay_%s.csv" % (label.split(",")[0].replace(" ", "_"), k)) for k in "ab")
    ra = run("serve", "--headless", "--replay", record, "--frames", a, text=True)
    rb = run("serve", "--headless", "--replay", record, "--frames", b, text=True)
    check("%s: the recording replays to the same frames twice, and the same events" % label,
          ra.returncode == 0 and rb.returncode == 0 and open(a, "rb").read() == open(b, "rb").read() and
          sorted(x for x in ra.stdout.splitlines() if json.loads(x).get("event") != "state") ==
          sorted(json.dumps(e, separators=(",", ":")) for e in events if e.get("event") != "state"),
          ra.stderr[-300:])
    s = summary(err)
    if kept_every_deadline(s):
        check("%s: replay = the live run's frames, bit for bit" % label, open(live_frames, "rb").read() == open(a, "rb").read())
    else:
        print("note  %s: live run missed deadlines (%r): live = replay frames not compared" % (label, s))
    return a
