#!/usr/bin/env python3
"""Type lines; the face says them. A leading keyword sets the emotion
(happy, sad, surprised, afraid, angry, disgusted); a new line interrupts
what is being said. Python standard library only; starts `mien serve` itself.

    examples/live/chat.py [--mien build/host/firmware/cli/mien]
"""
import argparse
import json
import subprocess
import sys
import threading

EMOTIONS = {"happy": "happiness", "sad": "sadness", "surprised": "surprise", "afraid": "fear", "angry": "anger",
            "disgusted": "disgust"}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mien", default="mien")
    a = ap.parse_args()
    server = subprocess.Popen([a.mien, "serve", "--headless", "--stdio"], stdin=subprocess.PIPE,
                              stdout=subprocess.PIPE, text=True, bufsize=1)

    def show_events():
        for line in server.stdout:
            e = json.loads(line)
            if e["event"] in ("word", "ended", "interrupted", "error", "warning"):
                print("  <", e["event"], e.get("text", e.get("message", "")), flush=True)

    threading.Thread(target=show_events, daemon=True).start()
    n = 0
    for line in sys.stdin:
        words = line.split()
        if not words:
            continue
        n += 1
        request = {"type": "say", "id": n, "text": line.strip()}
        if words[0].lower() in EMOTIONS:
            request["emotion"] = {EMOTIONS[words[0].lower()]: 0.8}
            request["text"] = " ".join(words[1:]) or "Hm."
        if n > 1:
            server.stdin.write(json.dumps({"type": "interrupt"}) + "\n")
        server.stdin.write(json.dumps(request) + "\n")
        server.stdin.flush()
    server.stdin.close()
    return server.wait()


if __name__ == "__main__":
    raise SystemExit(main())
