#!/usr/bin/env python3
"""End-to-end tests of the servo controllers and `mien servo`: the Maestro's
bytes and the PCA9685's I2C lines as `--capture` writes them, decoded here
independently of the C++ (the compact protocol from Pololu's user's guide,
the PCA9685's registers from NXP's datasheet), for `mien stream` and for
`mien servo set|sweep|center` on every servo transport (hid, maestro,
pca9685). Prints 'N passed, N failed' and exits non-zero on any failure."""
import os
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
import mien_cli  # noqa: E402


def maestro_packets(data):
    """The compact protocol's packets: (command, channel, values); None where a byte is not a valid packet."""
    out, i = [], 0
    while i < len(data):
        c = data[i]
        if c in (0x84, 0x87, 0x89):
            body = data[i + 1:i + 4]
            if len(body) != 3 or any(b & 0x80 for b in body):
                return None
            out.append((c, body[0], [body[1] | body[2] << 7]))
            i += 4
        elif c == 0x9F:
            count, first = data[i + 1], data[i + 2]
            body = data[i + 3:i + 3 + 2 * count]
            if count == 0 or len(body) != 2 * count or any(b & 0x80 for b in body) or first & 0x80:
                return None
            out.append((c, first, [body[2 * k] | body[2 * k + 1] << 7 for k in range(count)]))
            i += 3 + 2 * count
        elif c == 0xA1:
            out.append((c, None, []))
            i += 1
        else:
            return None
    return out


def maestro_targets(packets):
    """Per channel, its targets in order (quarter-µs), from Set Target and Set Multiple Targets."""
    t = {}
    for c, ch, values in packets:
        if c in (0x84, 0x9F):
            for k, v in enumerate(values):
                t.setdefault(ch + k, []).append(v)
    return t


class Pca9685:
    """The registers a replayed capture leaves: auto-increment, PRE_SCALE only while asleep."""

    def __init__(self):
        self.regs = [0] * 256
        self.regs[0x00], self.regs[0x01], self.regs[0xFE] = 0x11, 0x04, 0x1E
        for ch in range(16):
            self.regs[0x09 + 4 * ch] = 0x10
        self.ignored_prescale = 0
        self.history = {ch: [] for ch in range(16)}  # OFF counts (None = full off) after each write

    def write(self, data):
        ptr = data[0]
        for b in data[1:]:
            if ptr == 0xFE and not self.regs[0] & 0x10:
                self.ignored_prescale += 1
            else:
                self.regs[ptr] = b
            ptr = (0 if ptr == 0x45 else ptr + 1) if self.regs[0] & 0x20 else ptr
        for ch in range(16):
            self.history[ch].append(self.off(ch))

    def off(self, ch):
        base = 0x06 + 4 * ch
        return None if self.regs[base + 3] & 0x10 else self.regs[base + 2] | (self.regs[base + 3] & 0x0F) << 8


def replay_pca(text):
    chip, bad = Pca9685(), []
    for line in text.splitlines():
        words = line.split()
        if len(words) < 2 or words[0] != "40" or any(len(w) != 2 for w in words):
            bad.append(line)
            continue
        chip.write([int(w, 16) for w in words[1:]])
    return chip, bad


def us_of(count):  # a PCA9685 count at 25 MHz, prescale 121
    return count * 122 / 25.0


def main():
    args = mien_cli.arguments("boards", "examples")
    mien = mien_cli.Mien(args, timeout=60)
    check = mien_cli.Checks(verbose=False)
    tmp = tempfile.mkdtemp(prefix="mien-servo-")
    script = os.path.join(args.examples, "demo.xml")

    for name, says in (("maestro-head", b"transport maestro, 50 Hz, 12 servos"),
                       ("pca9685-head", b"transport pca9685, 50 Hz, 16 servos")):
        p = mien("board", "check", os.path.join(args.boards, "rigs", name, "board.toml"))
        check(f"board-check-{name}", p.returncode == 0 and says in p.stdout, (p.stdout, p.stderr))

    # stream --capture, Maestro: only valid packets; speed and acceleration unlimited on the device (the host
    # limits); jaw (ch 0, 1300..1700 us) in its limits and within its speed; the failsafe last
    cap = os.path.join(tmp, "head.maestro")
    p = mien("stream", script, "--board", "maestro-head", "--capture", cap)
    check("stream-maestro-exit", p.returncode == 0, p.stderr.decode())
    data = mien_cli.read_bytes(cap)
    packets = maestro_packets(data)
    check("stream-maestro-valid-packets", packets is not None and len(packets) > 100, data[:32])
    packets = packets or []
    setup = [(c, ch, v) for c, ch, v in packets[:24]]
    check("stream-maestro-device-limits-off", all(c in (0x87, 0x89) and v == [0] for c, ch, v in setup) and
          sorted({ch for _, ch, _ in setup}) == list(range(12)), setup[:4])
    check("stream-maestro-multiple-targets", any(c == 0x9F for c, _, _ in packets))
    check("stream-maestro-get-errors", any(c == 0xA1 for c, _, _ in packets))
    targets = maestro_targets(packets)
    jaw = targets.get(0, [])
    check("stream-maestro-jaw-limits", jaw and all(1300 * 4 <= v <= 1700 * 4 for v in jaw), (min(jaw), max(jaw)))
    check("stream-maestro-jaw-moves", jaw and max(jaw) > min(jaw))
    check("stream-maestro-jaw-slew", all(abs(b - a) <= 2500 * 4 // 50 + 1 for a, b in zip(jaw[:-1], jaw[1:-1])))
    check("stream-maestro-channels", sorted(targets) == list(range(12)), sorted(targets))
    last = packets[-11:] if packets else []  # the failsafe: 11 Set Targets (neck_pan holds)
    check("stream-maestro-failsafe-last", all(c == 0x84 for c, _, _ in last) and (0x84, 0, [1300 * 4]) in last and
          all(ch != 11 for _, ch, _ in last), last[:3])
    check("stream-maestro-summary", b"frames sent to the Maestro" in p.stderr and b"failsafe (neutral) sent" in p.stderr,
          p.stderr)
    cap2 = os.path.join(tmp, "head2.maestro")
    mien("stream", script, "--board", "maestro-head", "--capture", cap2)
    check("stream-maestro-deterministic", mien_cli.read_bytes(cap2) == data)

    # stream --capture, PCA9685: text lines replayed into a register model
    cap = os.path.join(tmp, "head.i2c")
    p = mien("stream", script, "--board", "pca9685-head", "--capture", cap)
    check("stream-pca-exit", p.returncode == 0, p.stderr.decode())
    text = open(cap).read() if os.path.exists(cap) else ""
    check("stream-pca-first-lines", text.startswith("40 00 31\n40 fe 79\n40 01 04\n"), text[:40])
    chip, bad = replay_pca(text)
    check("stream-pca-lines", not bad and len(text.splitlines()) > 50, bad[:3])
    check("stream-pca-prescale", chip.regs[0xFE] == 0x79 and chip.ignored_prescale == 0, (chip.regs[0xFE],))
    check("stream-pca-awake-ai-totem-pole", chip.regs[0] & 0x30 == 0x20 and chip.regs[1] == 0x04, chip.regs[:2])
    jaw = [c for c in chip.history[0] if c is not None]
    # the nearest counts (4.88 us each) to the limits: 1300 us is 266, 1700 us is 348
    check("stream-pca-jaw-limits", jaw and all(266 <= c <= 348 for c in jaw) and max(jaw) > min(jaw), (min(jaw), max(jaw)))
    check("stream-pca-failsafe", chip.off(0) == round(1300 * 4 * 25e6 / (4e6 * 122)), chip.off(0))

    # mien servo set, on each transport: the servo arrives within its limits and speed, then the failsafe
    cap = os.path.join(tmp, "set.maestro")
    p = mien("servo", "set", "--board", "maestro-head", "jaw", "1650", "--capture", cap)
    check("set-maestro-exit", p.returncode == 0, p.stderr.decode())
    packets = maestro_packets(mien_cli.read_bytes(cap)) or []
    jaw = maestro_targets(packets).get(0, [])
    check("set-maestro-arrives", 1650 * 4 in jaw and jaw[-2] == 1650 * 4 and jaw[-1] == 1300 * 4, jaw[-3:])
    check("set-maestro-slew", all(abs(b - a) <= 2500 * 4 // 50 + 1 for a, b in zip(jaw[:-2], jaw[1:-1])))
    check("set-maestro-ramps", jaw and jaw[0] < 1650 * 4, jaw[:2])  # not a jump
    others = maestro_targets(packets).get(5, [])
    check("set-maestro-others-neutral", others and all(v == 1500 * 4 for v in others), others[:3])

    cap = os.path.join(tmp, "set.i2c")
    p = mien("servo", "set", "--board", "pca9685-head", "0", "1650", "--capture", cap)
    check("set-pca-exit", p.returncode == 0, p.stderr.decode())
    chip, bad = replay_pca(open(cap).read() if os.path.exists(cap) else "")
    jaw = [c for c in chip.history[0] if c is not None]
    check("set-pca-arrives", not bad and jaw and max(jaw) == round(1650 * 4 * 25e6 / (4e6 * 122)), (max(jaw), bad[:2]))

    cap = os.path.join(tmp, "set.hid")
    p = mien("servo", "set", "--board", "hid-servo-head", "eyelid_left", "1200", "--capture", cap)
    check("set-hid-exit", p.returncode == 0, p.stderr.decode())
    blob = mien_cli.read_bytes(cap)
    reports = mien_cli.hid_reports(blob)
    lid = [mien_cli.hid_pulse_qus(r, 8) for r in reports[1:-1]]
    check("set-hid-arrives", lid and lid[-1] == 1200 * 4 and lid[0] > 1200 * 4, lid[:1] + lid[-1:])
    check("set-hid-failsafe-last", reports and reports[-1][2] & 4)

    # mien servo sweep: neutral -> min -> max -> neutral, slowly (200 us/s: 16 quarter-us a tick at 50 Hz)
    cap = os.path.join(tmp, "sweep.maestro")
    p = mien("servo", "sweep", "--board", "maestro-head", "upper_lip", "--capture", cap)
    check("sweep-maestro-exit", p.returncode == 0, p.stderr.decode())
    lip = maestro_targets(maestro_packets(mien_cli.read_bytes(cap)) or []).get(1, [])
    check("sweep-maestro-ends", lip and min(lip) == 1350 * 4 and max(lip) == 1650 * 4, (min(lip), max(lip)))
    check("sweep-maestro-order", lip and lip.index(1350 * 4) < lip.index(1650 * 4))
    check("sweep-maestro-slow", all(abs(b - a) <= 16 + 1 for a, b in zip(lip, lip[1:])))
    cap = os.path.join(tmp, "sweep.i2c")
    p = mien("servo", "sweep", "--board", "pca9685-head", "jaw", "--speed", "400", "--capture", cap)
    chip, bad = replay_pca(open(cap).read() if os.path.exists(cap) else "")
    jaw = [c for c in chip.history[0] if c is not None]
    check("sweep-pca", p.returncode == 0 and jaw and abs(us_of(max(jaw)) - 1700) < 5 and abs(us_of(min(jaw)) - 1300) < 5,
          (p.returncode, jaw[:1]))

    # mien servo center: every channel at neutral, on HID
    cap = os.path.join(tmp, "center.hid")
    p = mien("servo", "center", "--board", "hid-servo-head", "--capture", cap, "--hold", "0.5")
    blob = mien_cli.read_bytes(cap)
    reports = mien_cli.hid_reports(blob)
    mid = reports[len(reports) // 2] if reports else b"\0" * 64
    values = [mien_cli.hid_pulse_qus(mid, c) for c in range(16)]
    check("center-hid", p.returncode == 0 and values[0] == 1300 * 4 and values[1] == 1500 * 4 and values[8] == 1700 * 4,
          values)

    # bad arguments: exit 2, nothing written
    out = os.path.join(tmp, "never")
    p = mien("servo", "set", "--board", "maestro-head", "jaw", "1800", "--capture", out)
    check("set-beyond-limits", p.returncode == 2 and b"limits [1300, 1700]" in p.stderr and mien_cli.no_output(out),
          p.stderr)
    p = mien("servo", "set", "--board", "maestro-head", "jwa", "1500", "--capture", out)
    check("set-unknown-servo", p.returncode == 2 and b"did you mean 'jaw'" in p.stderr, p.stderr)
    p = mien("servo", "center", "--board", "sim")
    check("servo-no-servos", p.returncode == 2 and b"has no servos" in p.stderr, p.stderr)
    p = mien("servo", "set", "--board", "maestro-head", "0", "1500", "--require-hardware")
    check("servo-require-hardware", p.returncode == 1 and b"no Maestro at /dev/ttyACM0" in p.stderr, p.stderr)
    p = mien("stream", script, "--board", "pca9685-head", "--require-hardware")
    check("stream-pca-require-hardware", p.returncode == 1 and b"no PCA9685 at /dev/i2c-1 address 0x40" in p.stderr,
          p.stderr)

    # Ctrl-C in a real-time Maestro stream: exit 130, the failsafe last
    para = os.path.join(args.examples, "figure5-concatenation.xml")
    cap = os.path.join(tmp, "sigint.maestro")
    proc = mien.popen("stream", para, "--board", "maestro-head", "--capture", cap, "--realtime")
    mien_cli.interrupt_once_streaming(proc, cap)
    _, err = proc.communicate(timeout=30)
    packets = maestro_packets(mien_cli.read_bytes(cap)) or []
    check("sigint-maestro-exit", proc.returncode == 130 and b"mien: stopped:" in err, (proc.returncode, err))
    check("sigint-maestro-failsafe-last", packets[-11:] and (0x84, 0, [1300 * 4]) in packets[-11:], packets[-2:])

    # devices: the new sections are always there
    p = mien("devices")
    o = p.stdout.decode()
    check("devices-serial", p.returncode == 0 and ("Maestro serial ports" in o or "no Maestro serial ports found" in o), o)
    check("devices-i2c-spi", ("I2C buses:" in o or "no I2C buses found" in o) and
          ("SPI devices:" in o or "no SPI devices found" in o), o)
    return check.report()


if __name__ == "__main__":
    sys.exit(main())
