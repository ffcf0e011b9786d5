#!/usr/bin/env python3
"""End-to-end tests of the hardware commands: `mien board check`, `mien
devices`, `mien stream --capture` (HID reports and GPIO changes checked byte
by byte here, independently of the C++ decoders) and `--require-hardware`.
Prints 'N passed, N failed' and exits non-zero on any failure."""
import os
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
import mien_cli  # noqa: E402


# Mistakes at lines 4, 12 and 17 (the checks below look for each by position).
BAD_BOARD = ('name = "x"\ntransport = "hid"\ntick_hz = 50\ncolour = 3\n[hid]\nvendor_id = 1\nproduct_id = 2\n'
             '[[servo]]\nname = "jaw"\nchannel = 0\npulse_min_us = 1700\npulse_max_us = 1300\npulse_neutral_us = 1500\n'
             'max_speed_us_per_s = 100\nmax_accel_us_per_s2 = 100\nfailsafe = "neutral"\n'
             'sources = [ { param = "masseterr" } ]\n')


def main():
    args = mien_cli.arguments("boards", "examples")
    mien = mien_cli.Mien(args, timeout=60)
    check = mien_cli.Checks(verbose=False)
    tmp = tempfile.mkdtemp(prefix="mien-hw-")
    script = os.path.join(args.examples, "demo.xml")

    # board check: every shipped board is ok
    for name in sorted(os.listdir(args.boards)):
        path = os.path.join(args.boards, name, "board.toml")
        if not os.path.exists(path):
            continue
        p = mien("board", "check", path)
        check(f"board-check-{name}", p.returncode == 0 and b": ok: board '" in p.stdout, p.stderr.decode())

    # board check: bad files, exit 2, FILE:LINE:COL: error:, nothing on stdout, every problem
    bad = mien_cli.write(os.path.join(tmp, "bad.toml"), BAD_BOARD)
    p = mien("board", "check", bad)
    lines = p.stderr.decode().splitlines()
    ok, detail = mien_cli.bad_input(p, bad)
    check("board-check-bad: exit 2, nothing on stdout, FILE:LINE:COL: error: lines", ok and len(lines) >= 3, detail)
    check("board-check-bad-unknown-key", any(":4:1: error: unknown key 'colour'" in l for l in lines), lines)
    check("board-check-bad-param", any(":17:23: error: unknown parameter 'masseterr' (did you mean 'masseter'?)" in l
                                       for l in lines), lines)
    check("board-check-bad-limits", any(":12:16: error: pulse limits out of order" in l for l in lines), lines)

    # devices: exit 0 whatever is attached; says so when nothing is
    p = mien("devices")
    out = p.stdout.decode()
    check("devices-exit", p.returncode == 0, p.stderr)
    check("devices-hid-line", "no HID devices found" in out or "HID devices:" in out, out)
    check("devices-gpio-line", "no GPIO chips found" in out or "GPIO chips:" in out, out)

    # stream --capture, HID: exact 64-byte reports, CRC-valid, failsafe first and last, pulses in limits
    cap = os.path.join(tmp, "head.hid")
    p = mien("stream", script, "--board", "hid-servo-head", "--capture", cap)
    check("stream-hid-exit", p.returncode == 0, p.stderr.decode())
    data = mien_cli.read_bytes(cap)
    check("stream-hid-size", len(data) > 0 and len(data) % 64 == 0, len(data))
    check("stream-hid-no-partial", not os.path.exists(cap + ".partial"))
    reports = mien_cli.hid_reports(data)
    ok_crc = all(r[0] == 1 and r[1] == 1 and int.from_bytes(r[62:64], "little") == mien_cli.hid_crc16(r[1:62])
                 for r in reports)
    check("stream-hid-crc", ok_crc and len(reports) > 10)
    if reports:
        check("stream-hid-failsafe-first", reports[0][2] & 4 and reports[-1][2] & 4, (reports[0][2], reports[-1][2]))
        seqs = [int.from_bytes(r[3:5], "little") for r in reports]
        check("stream-hid-sequence", all(b == (a + 1) & 0xFFFF for a, b in zip(seqs, seqs[1:])), seqs[:5])
        jaw = [mien_cli.hid_pulse_qus(r, 0) for r in reports[1:-1]]
        check("stream-hid-jaw-limits", all(1300 * 4 <= v <= 1700 * 4 for v in jaw), (min(jaw), max(jaw)))
        check("stream-hid-jaw-moves", max(jaw) > min(jaw), (min(jaw), max(jaw)))
        check("stream-hid-jaw-slew", all(abs(b - a) <= 2500 * 4 // 50 + 1 for a, b in zip(jaw, jaw[1:])))
        check("stream-hid-count", all(r[10] == 16 for r in reports), reports[0][10])
        ticks = [int.from_bytes(r[5:9], "little") for r in reports[1:-1]]
        check("stream-hid-ticks-at-board-rate", ticks[:3] == [0, 2, 4], ticks[:3])  # demo.xml at 100 Hz, board 50 Hz
    # the same capture again: byte-identical (simulated time, deterministic)
    cap2 = os.path.join(tmp, "head2.hid")
    mien("stream", script, "--board", "hid-servo-head", "--capture", cap2)
    check("stream-hid-deterministic", os.path.exists(cap2) and mien_cli.read_bytes(cap2) == data)

    # stream --capture, LED: header, then one byte per change; replaying the changes through an independent
    # MAX7219 model gives six modules switched on with a blank, shut-down end
    cap = os.path.join(tmp, "face.gpio")
    p = mien("stream", script, "--board", "rpi-led-face", "--capture", cap)
    check("stream-led-exit", p.returncode == 0, p.stderr.decode())
    blob = mien_cli.read_bytes(cap)
    header, _, changes = blob.partition(b"\n")
    check("stream-led-header", header == b"MIENGPIO1 GPIO10 GPIO11 GPIO8", header)
    regs = [dict() for _ in range(6)]
    lit_max = 0
    for words in mien_cli.max7219_latches(changes):
        for m in range(6):
            reg, d = (words[m] >> 8) & 15, words[m] & 255
            if reg:
                regs[m][reg] = d
        lit_max = max(lit_max, sum(bin(regs[m].get(r, 0)).count("1") for m in range(6) for r in range(1, 9)))
    check("stream-led-lit", lit_max > 20, lit_max)
    check("stream-led-blank-at-end", all(regs[m].get(0x0C) == 0 and all(regs[m].get(r, 0) == 0 for r in range(1, 9))
                                         for m in range(6)), regs)

    # --require-hardware with no such device: exit 1, one line saying what was seen
    p = mien("stream", script, "--board", "hid-servo-head", "--require-hardware")
    check("stream-require-hardware", p.returncode == 1 and b"no HID device 1209:0001 found (seen: " in p.stderr,
          (p.returncode, p.stderr))
    # a bad board: exit 2 before anything happens
    p = mien("stream", script, "--board", bad)
    check("stream-bad-board", p.returncode == 2 and p.stdout == b"", p.returncode)
    p = mien("stream", script, "--board", "no-such-board")
    check("stream-unknown-board", p.returncode == 2 and b"boards: " in p.stderr, p.stderr)
    # a bad script with a capture: exit 2, no file written
    badxml = mien_cli.write(os.path.join(tmp, "bad.xml"), '<SMILE time="0"/>\n')
    cap = os.path.join(tmp, "never.hid")
    p = mien("stream", badxml, "--board", "hid-servo-head", "--capture", cap)
    check("stream-bad-script", p.returncode == 2 and mien_cli.no_output(cap), p.returncode)

    # Ctrl-C in a real-time stream: exit 130, the LEDs blanked and shut down, the HID failsafe sent last
    para = os.path.join(args.examples, "figure5-concatenation.xml")  # 10 s long: still running when interrupted
    for board, name in (("rpi-led-face", "sigint.gpio"), ("hid-servo-head", "sigint.hid")):
        cap = os.path.join(tmp, name)
        proc = mien.popen("stream", para, "--board", board, "--capture", cap, "--realtime")
        mien_cli.interrupt_once_streaming(proc, cap)
        _, err = proc.communicate(timeout=30)
        check(f"sigint-{board}-exit", proc.returncode == 130, (proc.returncode, err))
        check(f"sigint-{board}-stopped", b"mien: stopped:" in err, err)
        blob = mien_cli.read_bytes(cap)
        if board == "hid-servo-head":
            check("sigint-hid-failsafe-last", len(blob) >= 128 and len(blob) % 64 == 0 and blob[-64 + 2] & 4, len(blob))
            check("sigint-hid-stopped-early", len(blob) // 64 < 400, len(blob) // 64)  # 10 s at 50 Hz would be 500
        else:
            # the end of the capture: shutdown (register 0x0C = 0) latched into all six modules
            check("sigint-led-blanked", b"\n" in blob and len(blob) > 1000, len(blob))
            last = None
            for last in mien_cli.max7219_latches(blob.partition(b"\n")[2]):
                pass
            check("sigint-led-shutdown-last", last == [0x0C00] * 6, last)

    return check.report()


if __name__ == "__main__":
    sys.exit(main())
