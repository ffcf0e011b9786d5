#!/usr/bin/env python3
"""Says one sentence with an emotion through `mien serve` and prints its events.
Python standard library only. This build of mien serves stdin/stdout, so the
client starts the server itself:

    examples/live/say.py "Hello there." --emotion happiness=0.7 [--mien build/host/firmware/cli/mien]
"""
import argparse
import json
import subprocess


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("text")
    ap.add_argument("--emotion", default="happiness=0.6", help="NAME=INTENSITY,...")
    ap.add_argument("--voice", default="en-us")
    ap.add_argument("--mien", default="mien")
    a = ap.parse_args()
    emotion = {k: float(v) for k, v in (kv.split("=") for kv in a.emotion.split(",") if kv)}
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
