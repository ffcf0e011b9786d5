"""The scaffolding every python CLI test of mien shares: the command line the
tests are started with (--mien, --emulator), running `mien` (under the cross
build's emulator where there is one), counting checks, and the bad-input
contract (exit 2, one `FILE:LINE:COL: error: ...` line per problem on stderr,
nothing on stdout, no output file, not even OUT.partial).

A test script imports it with

    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
    import mien_cli

and ends with `return checks.report()` (prints 'N passed, N failed'; the
exit status is 1 on any failure, which is what ctest looks at)."""
import argparse
import os
import re
import shlex
import shutil
import signal
import subprocess
import time
import zlib

# Seconds one mien command may take before the test fails instead of hanging.
DEFAULT_TIMEOUT = 120


def sample_every():
    """N of MIEN_TEST_SAMPLE=N (the sanitizer preset's normal run sets it,
    tests/firmware/cli/CMakeLists.txt): a slow suite then runs about one case
    in N. Unset, empty or 1: every case (the long runs, scripts/long-tests)."""
    n = os.environ.get("MIEN_TEST_SAMPLE", "")
    return max(1, int(n)) if n else 1


def sampled(items, key=str):
    """The items a sampled run keeps: those whose key's CRC-32 is 0 modulo N,
    the same ones every run and on every machine (not Python's salted hash);
    all of them when N is 1."""
    n = sample_every()
    return [x for x in items if n == 1 or zlib.crc32(key(x).encode()) % n == 0]


def arguments(*required, optional=()):
    """The test's command line: --mien (the binary), --emulator (a CMake list,
    ';'-separated, e.g. qemu-aarch64;-L;/usr/aarch64-linux-gnu; empty on the
    host) and one required --NAME for each of `required` (paths the test
    reads); each of `optional` is an --NAME that defaults to ''."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--mien", required=True)
    ap.add_argument("--emulator", default="")
    for name in required:
        ap.add_argument("--" + name, required=True)
    for name in optional:
        ap.add_argument("--" + name, default="")
    return ap.parse_args()


class Mien:
    """Runs `mien ARGS...` and returns the subprocess.CompletedProcess (bytes
    unless text=True). resolve_emulator: look the emulator's program up on PATH
    now, for tests that run mien with an empty PATH."""

    def __init__(self, args, timeout=DEFAULT_TIMEOUT, resolve_emulator=False):
        self.prefix = shlex.split(args.emulator.replace(";", " "))
        if self.prefix and resolve_emulator:
            self.prefix[0] = shutil.which(self.prefix[0]) or self.prefix[0]
        self.argv = self.prefix + [args.mien]
        self.emulated = bool(self.prefix)
        self.timeout = timeout

    def __call__(self, *args, env=None, timeout=None, text=False, wrapper=()):
        """wrapper: a program mien runs under (e.g. ['xvfb-run', '-a'])."""
        return subprocess.run(list(wrapper) + self.argv + [str(a) for a in args], capture_output=True, text=text,
                              env=env, timeout=timeout or self.timeout)

    def popen(self, *args, **kwargs):
        """A mien running in the background (stderr piped unless told otherwise)."""
        kwargs.setdefault("stderr", subprocess.PIPE)
        return subprocess.Popen(self.argv + [str(a) for a in args], **kwargs)


class Checks:
    """check(name, condition, detail): counts, prints 'ok    NAME' (verbose) or
    'FAIL  NAME: DETAIL'. report() prints the totals and returns the exit status."""

    def __init__(self, verbose=True):
        self.passed = 0
        self.failed = []
        self.verbose = verbose

    def __call__(self, name, cond, detail=""):
        if cond:
            self.passed += 1
            if self.verbose:
                print("ok    " + name)
        else:
            self.failed.append(name)
            print("FAIL  " + name + (": " + str(detail) if detail != "" else ""))
        return bool(cond)

    def report(self):
        print("%d passed, %d failed" % (self.passed, len(self.failed)))
        return 1 if self.failed else 0


def write(path, content):
    """Writes str (as UTF-8) or bytes to path; returns path."""
    with open(path, "wb") as f:
        f.write(content if isinstance(content, bytes) else content.encode())
    return path


def read_bytes(path):
    """The file's bytes, b'' where there is no such file."""
    if not os.path.exists(path):
        return b""
    with open(path, "rb") as f:
        return f.read()


def read_text(path):
    """The file's text, '' where there is no such file."""
    return read_bytes(path).decode()


def no_output(path):
    """Nothing written at path: neither the file nor its PATH.partial."""
    return not os.path.exists(path) and not os.path.exists(path + ".partial")


def _text(stream):
    return stream.decode(errors="replace") if isinstance(stream, bytes) else stream


def diagnostics(where, stderr):
    """stderr's `WHERE:LINE:COL: error: MESSAGE` lines as (line, col, message);
    None if stderr is empty or any line is something else."""
    lines = _text(stderr).splitlines()
    found = []
    for ln in lines:
        m = re.match(re.escape(where) + r":(\d+):(\d+): error: (.*)", ln)
        if m is None:
            return None
        found.append((int(m.group(1)), int(m.group(2)), m.group(3)))
    return found or None


def bad_input(r, where, line=None, col=None, pattern=None, count=None):
    """(ok, detail) for a run that read bad input: exit 2, nothing on stdout,
    every stderr line a diagnostic naming `where`; the first at line:col (each
    None for any) with a message matching the regex pattern; count: exactly so
    many lines."""
    found = diagnostics(where, r.stderr)
    first = found[0] if found else None
    ok = (r.returncode == 2 and len(r.stdout) == 0 and first is not None and (line is None or first[0] == line)
          and (col is None or first[1] == col) and (pattern is None or re.search(pattern, first[2]) is not None)
          and (count is None or len(found) == count))
    return ok, "exit %d, stdout %d bytes, stderr %r" % (r.returncode, len(r.stdout), _text(r.stderr)[:300])


def hid_reports(blob):
    """A HID capture (`stream --capture` on a hid board) as its 64-byte reports."""
    return [blob[i:i + 64] for i in range(0, len(blob), 64)]


def hid_pulse_qus(report, channel):
    """A HID report's pulse for channel in quarter-µs (16 bits little-endian from byte 11)."""
    return int.from_bytes(report[11 + 2 * channel:13 + 2 * channel], "little")


def hid_crc16(data):
    """CRC-16/CCITT-FALSE (polynomial 0x1021, initial 0xFFFF): the HID report's checksum."""
    c = 0xFFFF
    for b in data:
        c ^= b << 8
        for _ in range(8):
            c = ((c << 1) ^ 0x1021) & 0xFFFF if c & 0x8000 else (c << 1) & 0xFFFF
    return c


def max7219_latches(changes):
    """Replays a GPIO capture's changes (one byte each: line << 1 | level; line
    0 DIN, 1 CLK, 2 LOAD) through six daisy-chained MAX7219 shift registers,
    independently of the C++ model: yields the six 16-bit words each LOAD
    rising edge latches (module 0 nearest DIN)."""
    level = [0, 0, 0]
    shift = [0] * 6
    for byte in changes:
        line, v = byte >> 1, byte & 1
        if line == 1 and v and not level[1]:
            carry = level[0]
            for m in range(6):
                out = shift[m] >> 15
                shift[m] = ((shift[m] << 1) | carry) & 0xFFFF
                carry = out
        if line == 2 and v and not level[2]:
            yield list(shift)
        level[line] = v


def interrupt_once_streaming(proc, capture):
    """Ctrl-C a `stream --capture CAPTURE` once frames are being written (the
    capture's .partial has bytes), not after a fixed sleep: under load a fixed
    time can end before mien has even installed its handler. Waits 30 s at most."""
    partial = capture + ".partial"
    for _ in range(600):
        if proc.poll() is not None or (os.path.exists(partial) and os.path.getsize(partial) > 0):
            break
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
