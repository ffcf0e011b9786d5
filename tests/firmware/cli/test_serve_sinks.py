#!/usr/bin/env python3
"""`mien serve --board`: the board's sink and say's own audio.
 * Each rig (HID, Maestro, PCA9685, LED) with --capture: the live capture is
   the one `--replay` of the same recording writes, byte for byte (the same
   frames through the same rig), when the paced loop dropped no frame; the
   HID capture's reports are CRC-valid with the failsafe first and last.
 * Ctrl-C on a rig with stdin still open, and with --listen: exit 130, the
   failsafe sent last.
 * The sim window (X11 under xvfb-run when there is one, else SDL's dummy
   video driver) presents frames.
 * say's audio (SDL's disk driver writes the samples to a file): the first
   sound falls where the audio state says the clip starts plus the first
   word's time; an interrupt cuts it (silent from its stop sample on, heard
   after the word the face had shown); --no-audio plays none.
Prints 'N passed, N failed'."""
import array
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
import mien_cli  # noqa: E402

RIGS = ("hid-servo-head", "maestro-head", "pca9685-head", "rpi-led-face")
REQUESTS = [{"type": "say", "id": "a", "text": "Hi there."}, {"type": "look", "id": "l", "yaw": 0.3, "head": 0}]
RATE = 22050


def lines(requests):
    return "".join(json.dumps(r) + "\n" for r in requests).encode()


def summary(stderr):
    m = re.search(r"mien serve: (\{.*\})", stderr)
    return json.loads(m.group(1)) if m else {}


def env_with(**kw):
    e = dict(os.environ)
    e.update(kw)
    return e


def check_rigs(mien, check, tmp, boards):
    results = {}

    def one(board):
        cap, rec = os.path.join(tmp, board + ".live"), os.path.join(tmp, board + ".rec")
        live = subprocess.run(mien.argv + ["serve", "--stdio", "--no-audio", "--board", board, "--capture", cap,
                                           "--record", rec], input=lines(REQUESTS), capture_output=True, timeout=120,
                              env=env_with(MIEN_BOARDS_DIR=boards))
        rcap = os.path.join(tmp, board + ".replay")
        replay = subprocess.run(mien.argv + ["serve", "--replay", rec, "--board", board, "--capture", rcap],
                                capture_output=True, timeout=120, env=env_with(MIEN_BOARDS_DIR=boards))
        results[board] = (live, replay, cap, rcap)

    for b in RIGS:  # one after another: side by side the paced loops drop frames on a loaded machine
        one(b)
    for board in RIGS:
        live, replay, cap, rcap = results[board]
        err = live.stderr.decode(errors="replace")
        check("%s: live serve to the capture (exit 0)" % board, live.returncode == 0, err[-300:])
        check("%s: replay to the capture (exit 0)" % board, replay.returncode == 0, replay.stderr[-300:])
        data, again = mien_cli.read_bytes(cap), mien_cli.read_bytes(rcap)
        # Live equals replay when nothing reached the tick side late (a starved session or tick thread:
        # the summary counts it) and the paced loop showed every tick once.
        got = summary(err)
        pace = got.get("pace", {})
        clean = (pace.get("dropped_frames", 1) == 0 and pace.get("repeated_frames", 1) == 0
                 and all(got.get(k, 0) == 0 for k in ("late_movements", "late_segments", "late_cancels")))
        if clean:
            check("%s: the live capture is the replay's, byte for byte" % board, len(data) > 0 and data == again,
                  (len(data), len(again), got))
        else:
            print("note  %s: frames late or dropped under load (%s): byte equality not checked" % (board, got))
        check("%s: the rig was made safe" % board, b"failsafe" in live.stderr or b"LEDs blanked" in live.stderr, err)
        if board == "hid-servo-head" and data:
            reports = mien_cli.hid_reports(data)
            check("hid: reports CRC-valid, failsafe first and last",
                  all(int.from_bytes(r[62:64], "little") == mien_cli.hid_crc16(r[1:62]) for r in reports)
                  and reports[0][2] & 4 and reports[-1][2] & 4, len(reports))
            jaw = [mien_cli.hid_pulse_qus(r, 0) for r in reports[1:-1]]
            check("hid: the jaw moves with the speech", max(jaw) > min(jaw), (min(jaw), max(jaw)))


def check_interrupt(mien, check, tmp, boards, listen=False):
    """--stdio with stdin still open, or --listen (the server would take the signal but for the rig)."""
    what = "Ctrl-C on a rig with --listen" if listen else "Ctrl-C on a rig"
    cap = os.path.join(tmp, "sigint-listen.hid" if listen else "sigint.hid")
    via = ["--listen", "127.0.0.1:0"] if listen else ["--stdio"]
    proc = subprocess.Popen(mien.argv + ["serve"] + via + ["--no-audio", "--board", "hid-servo-head",
                                                           "--capture", cap], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env_with(MIEN_BOARDS_DIR=boards))
    if not listen:
        proc.stdin.write(lines(REQUESTS))
        proc.stdin.flush()  # stdin stays open: only Ctrl-C ends it
    mien_cli.interrupt_once_streaming(proc, cap)  # the idle life moves the head: the capture grows
    _, err = proc.communicate(timeout=30)
    check(what + ": exit 130", proc.returncode == 130, (proc.returncode, err[-300:]))
    blob = mien_cli.read_bytes(cap)
    check(what + ": the failsafe sent last", len(blob) >= 128 and len(blob) % 64 == 0 and blob[-64 + 2] & 4,
          len(blob))


def check_window(mien, check):
    """X11 under xvfb-run when there is one (CI's setup-deps installs it), else SDL's dummy video driver."""
    if shutil.which("xvfb-run") is not None:
        # X11's and the GL driver's own allocations live until exit (as cli.sim's play under xvfb)
        wrapper, env, what = ["xvfb-run", "-a"], env_with(SDL_VIDEODRIVER="x11", ASAN_OPTIONS="detect_leaks=0"), "X11 under xvfb"
    else:
        wrapper, env, what = [], env_with(SDL_VIDEODRIVER="dummy"), "dummy video"
    r = subprocess.run(wrapper + mien.argv + ["serve", "--stdio", "--no-audio"], input=lines(REQUESTS),
                       capture_output=True, timeout=120, env=env)
    m = re.search(rb"window (\d+)x(\d+), (\d+) frames presented", r.stderr)
    check("window (%s): exit 0, frames presented" % what, r.returncode == 0 and m and int(m.group(3)) > 0,
          r.stderr[-300:])


def read_events(proc, events, done):
    for raw in proc.stdout:
        if raw.strip():
            events.append(json.loads(raw))
    done.set()


def wait_for(events, pred, timeout=30):
    end = time.time() + timeout
    while time.time() < end:
        for e in list(events):
            if pred(e):
                return e
        time.sleep(0.01)
    return None


def check_audio(mien, check, tmp):
    raw = os.path.join(tmp, "audio.raw")
    proc = subprocess.Popen(mien.argv + ["serve", "--stdio", "--headless"], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            env=env_with(SDL_AUDIODRIVER="disk", SDL_DISKAUDIOFILE=raw))
    events, done = [], threading.Event()
    threading.Thread(target=read_events, args=(proc, events, done), daemon=True).start()
    say = {"type": "say", "id": "a", "text": "Hello there, this sentence is long enough to be cut short."}
    proc.stdin.write(lines([say]))
    proc.stdin.flush()
    word1 = wait_for(events, lambda e: e.get("event") == "word" and e.get("index") == 1)
    proc.stdin.write(lines([{"type": "interrupt", "id": "x"}, {"type": "state", "id": "s"}]))
    proc.stdin.close()
    done.wait(60)
    err = proc.stderr.read().decode(errors="replace")
    proc.wait(30)
    words = [e for e in events if e.get("event") == "word"]
    audio = summary(err).get("audio", {})
    last = audio.get("last", {})
    check("audio: a clip played and was cut", proc.returncode == 0 and audio.get("clips") == 1 and audio.get("cut") == 1,
          (proc.returncode, audio, err[-300:]))
    samples = array.array("h")
    with open(raw, "rb") as f:
        samples.frombytes(f.read())
    loud = [i for i, v in enumerate(samples) if v != 0]
    start, stop = last.get("start_sample", -10 ** 9), last.get("stop_sample", -1)
    if not (loud and words and word1):
        check("audio: sound in the file, word events", False, (len(loud), len(words), word1))
        return
    # SDL writes silent buffers before the device is unpaused, uncounted: the file's
    # sample 0 may lie up to two buffers before the device's first counted one.
    expect = start + words[0]["time"] * RATE
    lead = loud[0] - expect
    check("audio: the first sound at the clip's start + the first word's time (5 ms; the file's lead)",
          -110 <= lead <= 2 * audio.get("buffer_samples", 0) + 110, (loud[0], expect))
    check("audio: silent from the cut on", 0 <= stop and loud[-1] < stop + lead + 110, (loud[-1], stop, lead))
    # In the device's heard times (wall clock): a loaded machine calls the fake device's callback late, so
    # its sample count falls behind the clock the face keeps; the time the cut is heard only moves later.
    sound_ns, silent_ns = last.get("sound_ns", 0), last.get("silent_ns", 0)
    check("audio: the cut comes after the word the face showed",
          sound_ns > 0 and (silent_ns - sound_ns) / 1e9 >= word1["time"] - words[0]["time"] - 0.05,
          ((silent_ns - sound_ns) / 1e9, word1["time"] - words[0]["time"], audio))
    r = subprocess.run(mien.argv + ["serve", "--stdio", "--headless", "--no-audio"], input=lines([say]),
                       capture_output=True, timeout=120,
                       env=env_with(SDL_AUDIODRIVER="disk", SDL_DISKAUDIOFILE=raw + ".none"))
    check("--no-audio: no audio opened", r.returncode == 0 and "audio" not in summary(r.stderr.decode())
          and not os.path.exists(raw + ".none"), r.stderr[-300:])


def main():
    args = mien_cli.arguments("boards")
    mien = mien_cli.Mien(args, timeout=120)
    check = mien_cli.Checks(verbose=False)
    tmp = tempfile.mkdtemp(prefix="mien-sinks-")
    check_rigs(mien, check, tmp, args.boards)  # alone: the byte equality needs a paced loop that dropped nothing
    # A build without SDL2 (the cross builds) has neither sound nor window: it says so.
    probe = subprocess.run(mien.argv + ["serve", "--stdio", "--headless"], input=b"", capture_output=True, timeout=60,
                           env=env_with(SDL_AUDIODRIVER="dummy"))
    sdl = b"has no SDL2" not in probe.stderr
    if not sdl:
        print("note  this build has no SDL2: the audio and the window not checked")
    jobs = [(check_interrupt, (mien, check, tmp, args.boards)),
            (check_interrupt, (mien, check, tmp, args.boards, True))]
    if sdl:
        jobs += [(check_audio, (mien, check, tmp)), (check_window, (mien, check))]
    threads = [threading.Thread(target=f, args=a) for f, a in jobs]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return check.report()


if __name__ == "__main__":
    sys.exit(main())
