#!/usr/bin/env python3
"""End-to-end tests of the simulator's commands: `mien render` (frames,
contact sheet, audio, video, and no video without ffmpeg), `mien plot`
(SVG/PNG) and `mien play` under Xvfb. Prints 'N passed, N failed' and exits
non-zero on any failure."""
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
import mien_cli  # noqa: E402

SCRIPT = ('<PHONEME time="0" text="Hello there." />\n'
          '<EMOTIONDISPLAY time="0" duration="1.0" Happiness="1" />\n')


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n":
        return None
    return struct.unpack(">II", head[16:24])


def main():
    args = mien_cli.arguments()
    # The emulator's program is resolved now because one test empties PATH.
    mien = mien_cli.Mien(args, timeout=300, resolve_emulator=True)
    check = mien_cli.Checks(verbose=False)

    def run(*a, env=None, timeout=None, wrapper=()):
        return mien(*a, env=env, timeout=timeout, text=True, wrapper=wrapper)

    work = tempfile.mkdtemp(prefix="mien-sim-")
    script = mien_cli.write(os.path.join(work, "hello.xml"), SCRIPT)

    # render without ffmpeg on PATH: frames, contact sheet, audio; one line on why there is no video.
    empty_bin = os.path.join(work, "empty-bin")
    os.mkdir(empty_bin)
    env = dict(os.environ, PATH=empty_bin)
    out = os.path.join(work, "out")
    r = run("render", script, "-o", out, "--size", "96x72", "--fps", "10", env=env)
    check("render-no-ffmpeg exit", r.returncode == 0, r.stderr)
    frames = sorted(n for n in os.listdir(out) if re.fullmatch(r"frame_\d{5}\.png", n)) if os.path.isdir(out) else []
    check("render frames written", len(frames) >= 10 and frames[0] == "frame_00000.png", str(frames[:3]))
    check("render frames numbered without gaps", frames == [f"frame_{i:05d}.png" for i in range(len(frames))])
    check("render frame size", frames and png_size(os.path.join(out, frames[0])) == (96, 72))
    check("render contact sheet", os.path.exists(os.path.join(out, "contact.png")) and
          png_size(os.path.join(out, "contact.png")) is not None)
    check("render audio", os.path.getsize(os.path.join(out, "audio.wav")) > 1000 if os.path.exists(
        os.path.join(out, "audio.wav")) else False)
    check("render no video without ffmpeg", not os.path.exists(os.path.join(out, "video.mp4")))
    lines = [l for l in r.stderr.splitlines() if "ffmpeg" in l]
    check("render says why there is no video", len(lines) == 1 and "video.mp4" in lines[0], r.stderr)
    check("render leaves no partial files", not [n for n in os.listdir(out) if n.endswith(".partial")])

    # The same script renders byte-identical frames again.
    out2 = os.path.join(work, "out2")
    r2 = run("render", script, "-o", out2, "--size", "96x72", "--fps", "10", env=env)
    same = r2.returncode == 0 and all(
        mien_cli.read_bytes(os.path.join(out, n)) == mien_cli.read_bytes(os.path.join(out2, n)) for n in frames)
    check("render byte-identical twice", same)

    # With ffmpeg (the host installs it): a video.
    ffmpeg = shutil.which("ffmpeg")
    if ffmpeg and not mien.emulated:
        out3 = os.path.join(work, "out3")
        r3 = run("render", script, "-o", out3, "--size", "64x48", "--fps", "10")
        video = os.path.join(out3, "video.mp4")
        check("render video", r3.returncode == 0 and os.path.exists(video) and os.path.getsize(video) > 1000,
              r3.stderr)
        probe = subprocess.run([ffmpeg, "-hide_banner", "-i", video], capture_output=True, text=True, timeout=60)
        check("video has audio and video streams", "Video:" in probe.stderr and "Audio:" in probe.stderr,
              probe.stderr[-400:])

    # An ffmpeg that exits at once without reading a frame (the frames go to
    # its stdin while they are rendered): the frames are still written, one
    # line names the failure, exit 1, no video and no .partial left.
    if not mien.emulated:
        failing_bin = os.path.join(work, "failing-bin")
        os.mkdir(failing_bin)
        fake = mien_cli.write(os.path.join(failing_bin, "ffmpeg"), "#!/bin/sh\nexit 3\n")
        os.chmod(fake, 0o755)
        out4 = os.path.join(work, "out4")
        r4 = run("render", script, "-o", out4, "--size", "96x72", "--fps", "10", env=dict(os.environ, PATH=failing_bin))
        names = os.listdir(out4) if os.path.isdir(out4) else []
        check("render failing ffmpeg", r4.returncode == 1 and "no video.mp4: ffmpeg failed (exit status 3)" in r4.stderr,
              f"{r4.returncode} {r4.stderr}")
        check("render failing ffmpeg keeps the frames", sorted(n for n in names if n.startswith("frame_")) == frames)
        check("render failing ffmpeg leaves no video", "video.mp4" not in names and
              not [n for n in names if n.endswith(".partial")], str(names))

    # Bad input: exit 2, nothing on stdout, nothing written.
    r = run("render", script, "-o", os.path.join(work, "bad"), "--size", "640by480")
    check("render bad size", r.returncode == 2 and r.stdout == "" and "--size" in r.stderr and
          not os.path.exists(os.path.join(work, "bad")), r.stderr)
    bad_script = mien_cli.write(os.path.join(work, "bad.xml"),
                                '<MOVEMENT channel="emotion" time="0" duration="1" masseter="1.5"/>\n')
    ok, detail = mien_cli.bad_input(run("render", bad_script, "-o", os.path.join(work, "bad2")), bad_script, line=1)
    check("render bad script", ok and not os.path.exists(os.path.join(work, "bad2")), detail)

    # plot: SVG with one curve and legend entry per parameter, PNG, a typo.
    svg = os.path.join(work, "fig.svg")
    r = run("plot", script, "--params", "zygomatic_major_l,masseter,head_yaw", "-o", svg)
    text = mien_cli.read_text(svg)
    check("plot svg", r.returncode == 0 and text.count("<polyline") == 3 and "zygomatic_major_l" in text and
          "masseter" in text and "time (s)" in text, r.stderr)
    png = os.path.join(work, "fig.png")
    r = run("plot", script, "--params", "zygomatic_major_l", "-o", png, "--size", "600x300")
    check("plot png", r.returncode == 0 and png_size(png) == (600, 300), r.stderr)
    r = run("plot", script, "--params", "zygomatic_majr_l", "-o", os.path.join(work, "typo.svg"))
    check("plot unknown parameter", r.returncode == 2 and "did you mean 'zygomatic_major_l'" in r.stderr and
          not os.path.exists(os.path.join(work, "typo.svg")), r.stderr)
    r = run("plot", script, "--params", "masseter", "-o", os.path.join(work, "fig.gif"))
    check("plot bad extension", r.returncode == 2 and ".svg or .png" in r.stderr, r.stderr)
    # --trace shades where the resolver held a parameter back: a smile the
    # lip funneler of an "oo" blocks (a shaded band), and none without a conflict.
    conflict = mien_cli.write(os.path.join(work, "conflict.xml"),
                              '<CONFIG random_blinks="off" idle_motion="off" auto_signals="off"/>\n'
                              '<MOVEMENT channel="emotion" time="0" duration="3" zygomatic_major="0.8"/>\n'
                              '<PHONEME time="1" phones="u::300"/>\n')
    traced = os.path.join(work, "traced.svg")
    r = run("plot", conflict, "--params", "zygomatic_major_l", "--trace", "zygomatic_major_l", "-o", traced)
    shaded = mien_cli.read_text(traced).count("<rect x=")
    r2 = run("plot", conflict, "--params", "zygomatic_major_l", "--trace", "masseter", "-o", traced)
    unshaded = mien_cli.read_text(traced).count("<rect x=")
    # (the legend's colour swatch is a rect too: the band is one more)
    check("plot --trace shades the blocked smile", r.returncode == 0 and r2.returncode == 0 and
          shaded == unshaded + 1, "%s %d %d" % (r.stderr, shaded, unshaded))
    r = run("plot", conflict, "--params", "masseter", "--trace", "zygomatc_major_l", "-o", traced)
    check("plot --trace unknown parameter", r.returncode == 2 and "did you mean" in r.stderr, r.stderr)

    # play under Xvfb for a second: a window, frames presented.
    if not mien.emulated:
        xvfb = shutil.which("xvfb-run")
        check("xvfb-run installed", xvfb is not None)
        if xvfb:
            # SDL2 and libdbus keep allocations from their initialisation to
            # the process's end; in the sanitizer build LeakSanitizer would
            # report those as mien's (ASan's other checks stay on).
            env = dict(os.environ, ASAN_OPTIONS="detect_leaks=0")
            r = run("play", script, "--quit-after", "1", "--report", env=env, timeout=60, wrapper=[xvfb, "-a"])
            m = re.search(r"window (\d+)x(\d+), (\d+) frames presented, clock: (\S+)", r.stdout)
            check("play under xvfb", r.returncode == 0 and m is not None, r.stdout + r.stderr)
            if m:
                check("play window size", (m.group(1), m.group(2)) == ("640", "480"), m.group(0))
                # How many frames a second of wall clock presents depends on the
                # machine's load; that at least one was presented does not
                # (--quit-after waits for the first).
                check("play presented frames", int(m.group(3)) > 0, m.group(0))

    shutil.rmtree(work, ignore_errors=True)
    return check.report()


if __name__ == "__main__":
    sys.exit(main())
