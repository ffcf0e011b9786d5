#!/usr/bin/env python3
"""Says one sentence with an emotion through `mien serve` and prints its events.
Python standard library only. Starts the server itself over stdin/stdout, or
with --connect talks NDJSON over TCP to one started with --listen:

    examples/live/say.py "Hello there." --emotion happiness=0.7 [--mien build/host/bin/mien]
    mien serve --headless --listen 127.0.0.1:8765 &
    examples/live/say.py "Hello there." --connect 127.0.0.1:8765 [--token FILE]
"""
import argparse
import json
import socket
import subprocess


def over_tcp(address, token, request):
    host, _, port = address.rpartition(":")
    with socket.create_connection((host, int(port))) as s:
        if token:
            with open(token) as f:
                s.sendall(f.readline().strip().encode() + b"\n")
        s.sendall(json.dumps(request).encode() + b"\n")
        for line in s.makefile("r", encoding="utf-8"):
            print(line, end="")
            e = json.loads(line)
            if e.get("event") in ("ended", "interrupted", "error") and e.get("id", request["id"]) == request["id"]:
                return 0 if e["event"] == "ended" else 1
    return 1


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("text")
    ap.add_argument("--emotion", default="happiness=0.6", help="NAME=INTENSITY,...")
    ap.add_argument("--voice", default="en-us")
    ap.add_argument("--mien", default="mien")
    ap.add_argument("--connect", help="HOST:PORT of a `mien serve --listen`")
    ap.add_argument("--token", help="the server's --token FILE")
    a = ap.parse_args()
    emotion = {k: float(v) for k, v in (kv.split("=") for kv in a.emotion.split(",") if kv)}
    if a.connect:
        return over_tcp(a.connect, a.token, {"type": "say", "id": "1", "text": a.text, "voice": a.voice,
                                             "emotion": emotion})
    server = subprocess.Popen([a.mien, "serve", "--headless", "--stdio"], stdin=subprocess.PIPE,
                              stdout=subprocess.PIPE, text=True)
    request = {"type": "say", "id": "1", "text": a.text, "voice": a.voice, "emotion": emotion}
    server.stdin.write(json.dumps(request) + "\n")
    server.stdin.close()  # the server plays what it has, then ends
    for line in server.stdout:
        print(line, end="")
    return server.wait()


if __name__ == "__main__":
    raise SystemExit(main())
