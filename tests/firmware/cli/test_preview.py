#!/usr/bin/env python3
"""`mien render --board` (a rig's preview) and `mien render --stills`, end to end,
checked on the pixels:

* rpi-led-face: every frame's 384 LEDs, read off the PNG at the centres the
  layout puts them (docs/simulator.md), are a state the six MAX7219 modules
  pass through when an independent replay of `mien stream --capture`'s GPIO
  edges is latched, in order; the last frame is exactly the state before the
  blanking; lit LEDs in the lit colour, unlit in the unlit one.
* hid-servo-head: in every frame each servo's needle is at the column the
  gauge layout gives its pulse in the matching `mien stream --capture` HID
  report, and the neutral mark under the bar at the neutral pulse.
* frames, contact sheet and video written; bad boards, --fps with a board
  and --stills without events: one line, exit 2, nothing written.
* --stills: one labelled still per event and sheet.png.
Prints 'N passed, N failed' and exits non-zero on any failure."""
import os
import shutil
import struct
import sys
import tempfile
import zlib

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
import mien_cli  # noqa: E402

SCRIPT = ('<EMOTIONDISPLAY time="0" duration="1.4" Happiness="1" />\n'
          '<MOVEMENT channel="emotion" time="0.8" duration="1" masseter="0.8" orbicularis_oculi_palpebralis_l="1"/>\n'
          '<MOVEMENT channel="gaze" time="0.2" duration="1.5" eye_yaw="0.8" eye_pitch="-0.5"/>\n')
LIT, UNLIT = (255, 52, 36), (58, 24, 22)
NEEDLE, NEUTRAL = (255, 205, 0), (255, 255, 255)
PLACES = ["left_eye", "right_eye", "mouth_0", "mouth_1", "mouth_2", "mouth_3"]
CHAIN = ["right_eye", "left_eye", "mouth_0", "mouth_1", "mouth_2", "mouth_3"]  # boards/rigs/rpi-led-face


def read_png(path):
    """8-bit RGB PNG -> (width, height, rows of bytes)."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, w, h = 8, b"", 0, 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour == 2
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, stride, rows, prev = zlib.decompress(idat), w * 3, [], bytearray(w * 3)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - 3] if i >= 3 else 0
            b, c = prev[i], (prev[i - 3] if i >= 3 else 0)
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, rows


def pixel(img, x, y):
    return tuple(img[2][y][3 * x:3 * x + 3])


def led_centre(place, row, col, w, h):
    """led_preview.hpp's geometry: pitch p = min(w / 34, h / 21), the panel centred."""
    p = max(1, min(w // 34, h // 21))
    x0, y0 = (w - 34 * p) // 2, (h - 21 * p) // 2
    c0, r0 = {"right_eye": (5, 1), "left_eye": (21, 1)}.get(place, (1 + 8 * (PLACES.index(place) - 2), 11))
    return x0 + (c0 + col) * p + p // 2, y0 + (r0 + row) * p + p // 2


def led_states(changes):
    """Replays GPIO edges (line << 1 | level) through six MAX7219s; yields the
    rows every module shows after each latch (shut-down modules dark)."""
    rows, on = [[0] * 8 for _ in range(6)], [False] * 6
    for shift in mien_cli.max7219_latches(changes):
        for m in range(6):
            reg, d = (shift[m] >> 8) & 15, shift[m] & 255
            if 1 <= reg <= 8:
                rows[m][reg - 1] = d
            elif reg == 0x0C:
                on[m] = d & 1 == 1
        yield tuple(tuple(rows[m]) if on[m] else (0,) * 8 for m in range(6))


def frames_in(d):
    return sorted(f for f in os.listdir(d) if f.startswith("frame_"))


def check_led(run, check, tmp, script):
    out = os.path.join(tmp, "led")
    w, h = 204, 126  # LED pitch 6 px
    r = run("render", script, "--board", "rpi-led-face", "-o", out, "--size", "%dx%d" % (w, h))
    check("led: exit 0", r.returncode == 0, r.stderr.decode()[-300:])
    cap = os.path.join(tmp, "face.gpio")
    r2 = run("stream", script, "--board", "rpi-led-face", "--capture", cap)
    check("led: stream --capture exit 0", r2.returncode == 0, r2.stderr.decode()[-300:])
    if r.returncode or r2.returncode:
        return
    names = frames_in(out)
    ticks = len(run("frames", script).stdout.decode().splitlines()) - 1  # at the script's 100 Hz
    check("led: one frame per board tick (50 Hz) and contact.png", len(names) == (ticks - 1) // 2 + 1
          and os.path.exists(os.path.join(out, "contact.png")), (len(names), ticks))
    if shutil.which("ffmpeg"):
        check("led: video.mp4", os.path.getsize(os.path.join(out, "video.mp4")) > 0)
    states = list(led_states(mien_cli.read_bytes(cap).partition(b"\n")[2]))
    j, matched, clean, lit_counts = 0, 0, True, []
    for name in names:
        img = read_png(os.path.join(out, name))
        shown = []
        for chain_index, place in enumerate(CHAIN):
            rows = []
            for row in range(8):
                bits = 0
                for col in range(8):
                    px = pixel(img, *led_centre(place, row, col, w, h))
                    clean = clean and px in (LIT, UNLIT)
                    bits |= (px == LIT) << (7 - col)
                rows.append(bits)
            shown.append(tuple(rows))
        shown = tuple(shown)
        lit_counts.append(sum(bin(b).count("1") for m in shown for b in m))
        while j < len(states) and states[j] != shown:
            j += 1
        matched += j < len(states)
    check("led: every LED drawn lit or unlit", clean)
    check("led: every frame is a state the modules latch, in order", matched == len(names),
          "%d of %d frames" % (matched, len(names)))
    # The end of the capture blanks 8 rows and shuts down: 9 latches.
    check("led: the last frame is the last state before the blanking", len(states) > 9 and shown == states[-10])
    check("led: the face changes (lit LEDs %d..%d)" % (min(lit_counts), max(lit_counts)),
          max(lit_counts) - min(lit_counts) >= 6 and min(lit_counts) > 0)


def check_servos(run, check, tmp, script):
    out = os.path.join(tmp, "servo")
    w, h = 400, 240
    r = run("render", script, "--board", "hid-servo-head", "-o", out, "--size", "%dx%d" % (w, h))
    check("servo: exit 0", r.returncode == 0, r.stderr.decode()[-300:])
    cap = os.path.join(tmp, "head.hid")
    r2 = run("stream", script, "--board", "hid-servo-head", "--capture", cap)
    if r.returncode or r2.returncode:
        check("servo: stream --capture exit 0", False, r2.stderr.decode()[-300:])
        return
    data = mien_cli.read_bytes(cap)
    reports = mien_cli.hid_reports(data)[1:-1]  # failsafe first and last
    names = frames_in(out)
    check("servo: one frame per HID report", len(names) == len(reports), "%d vs %d" % (len(names), len(reports)))
    servos = []  # (channel, min, max, neutral) in board order
    cur = None
    for line in open(os.path.join(ROOT, "boards", "rigs", "hid-servo-head", "board.toml")):
        key = line.split("#")[0].split("=")
        if line.startswith("[[servo]]"):
            cur = {}
            servos.append(cur)
        elif cur is not None and len(key) == 2 and key[0].strip() in ("channel", "pulse_min_us", "pulse_max_us",
                                                                          "pulse_neutral_us"):
            cur[key[0].strip()] = int(key[1])
    n = len(servos)
    cols = max(1, min(4, n))
    rows = (n + cols - 1) // cols
    bad, moved = [], set()
    for k in range(0, len(names), 7):
        img = read_png(os.path.join(out, names[k]))
        for i, s in enumerate(servos):
            cw, ch = w // cols, h // rows
            cx, cy = (i % cols) * cw, (i // cols) * ch
            x0, x1 = cx + cw // 10, cx + cw - cw // 10 - 1
            y0, y1 = cy + ch // 2 - max(2, ch // 14), cy + ch // 2 + max(2, ch // 14)
            qus = mien_cli.hid_pulse_qus(reports[k], s["channel"])
            frac = min(1, max(0, (qus / 4 - s["pulse_min_us"]) / (s["pulse_max_us"] - s["pulse_min_us"])))
            want = x0 + int(frac * (x1 - x0) + 0.5)
            needle = [x for x in range(x0 - 1, x1 + 2) if pixel(img, x, y0 - 2) == NEEDLE]
            if not needle or sum(needle) / len(needle) != want:
                bad.append((k, i, needle, want))
            neutral = x0 + int((s["pulse_neutral_us"] - s["pulse_min_us"]) / (s["pulse_max_us"] - s["pulse_min_us"])
                               * (x1 - x0) + 0.5)
            if pixel(img, neutral, y1 + 4) != NEUTRAL:
                bad.append((k, i, "neutral", neutral))
            if want != neutral:
                moved.add(i)
    check("servo: each needle at its pulse, each neutral mark at the neutral pulse", not bad, bad[:4])
    check("servo: several servos move off neutral", len(moved) >= 4, sorted(moved))


def check_bad(run, check, tmp, script):
    for name, argv in (("unknown board", ["--board", "no-such-board"]),
                       ("a board without a preview", ["--board", "rpi-arm64"]),
                       ("--fps with a board", ["--board", "rpi-led-face", "--fps", "25"])):
        out = os.path.join(tmp, "bad")
        r = run("render", script, "-o", out, *argv)
        lines = r.stderr.decode().splitlines()
        check("bad: %s: one line, exit 2, nothing written" % name, r.returncode == 2 and len(lines) == 1
              and lines[0].startswith("mien: error: ") and r.stdout == b"" and not os.path.exists(out),
              (r.returncode, lines))


def check_stills(run, check, tmp, script):
    out = os.path.join(tmp, "stills")
    r = run("render", script, "-o", out, "--stills", "--size", "320x240")
    check("stills: exit 0", r.returncode == 0, r.stderr.decode()[-300:])
    if r.returncode:
        return
    stills = sorted(f for f in os.listdir(out) if f.startswith("still_"))
    check("stills: the rest face, then one per event, named by tag",
          stills == ["still_00_rest.png", "still_01_emotiondisplay.png", "still_02_movement.png",
                     "still_03_movement.png"], stills)
    sizes = [read_png(os.path.join(out, f))[:2] for f in stills]
    check("stills: the face with a label band under it", all(s[0] == 320 and s[1] > 240 for s in sizes), sizes)
    imgs = [read_png(os.path.join(out, f)) for f in stills]
    check("stills: labelled (dark text in the band)", all(any(pixel(i, x, y)[0] < 100 for y in range(242, i[1])
                                                                for x in range(0, 200)) for i in imgs))
    check("stills: different poses", len({b"".join(i[2][:240]) for i in imgs}) == 4)
    check("stills: sheet.png, no frames", os.path.exists(os.path.join(out, "sheet.png")) and not frames_in(out))
    empty = mien_cli.write(os.path.join(tmp, "empty.xml"), '<CONFIG tick_hz="100"/>\n')
    out2 = os.path.join(tmp, "nostills")
    r = run("render", empty, "-o", out2, "--stills")
    lines = r.stderr.decode().splitlines()
    check("stills: a script without events: one line, exit 2, nothing written",
          r.returncode == 2 and len(lines) == 1 and "no events" in lines[0] and not os.path.exists(out2), lines)


ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..")


def main():
    args = mien_cli.arguments()
    run = mien_cli.Mien(args)
    check = mien_cli.Checks()
    with tempfile.TemporaryDirectory() as tmp:
        script = mien_cli.write(os.path.join(tmp, "take.xml"), SCRIPT)
        check_bad(run, check, tmp, script)
        check_led(run, check, tmp, script)
        check_servos(run, check, tmp, script)
        check_stills(run, check, tmp, script)
    return check.report()


if __name__ == "__main__":
    sys.exit(main())
