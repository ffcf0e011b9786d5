#!/usr/bin/env python3
"""Exact instructions per tick of mien_worst_tick's scenarios (docs/performance.md, "The worst tick").

Runs the program under callgrind, collecting only inside
mien_worst_tick_one() (one tick: admit + step + pop the frame); the program
dumps the counters after every measured tick with the label "SCENARIO TICK".
Prints, per scenario, the average and the worst tick in instructions, and
the worst over all of them. Instruction counts repeat exactly.

Usage: worst_tick.py BUILD/bin/mien_worst_tick [RANDOM_PLANS]
"""
import glob
import os
import subprocess
import sys
import tempfile


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    binary = sys.argv[1]
    plans = sys.argv[2] if len(sys.argv) > 2 else "12"
    with tempfile.TemporaryDirectory(prefix="mien-worst-") as tmp:
        out = os.path.join(tmp, "cg.out")
        run = subprocess.run(
            ["valgrind", "--tool=callgrind", "--collect-atstart=no", "--toggle-collect=mien_worst_tick_one",
             "--dump-instr=no", "--dump-line=no", f"--callgrind-out-file={out}", binary, "1", plans],
            capture_output=True, text=True)
        if run.returncode != 0:
            sys.stderr.write(run.stdout + run.stderr)
            return 1
        for line in run.stdout.splitlines():
            if line.startswith("plan "):
                print(line)
        ticks = {}  # scenario -> [(tick, instructions)]
        order = []
        for path in sorted(glob.glob(out + ".*"), key=lambda p: int(p.rsplit(".", 1)[1])):
            label, ir = None, None
            with open(path) as f:
                for line in f:
                    if line.startswith("desc: Trigger: Client Request: "):
                        label = line[len("desc: Trigger: Client Request: "):].strip()
                    elif line.startswith("summary: "):
                        ir = int(line.split()[1])
                        break
            if label is None or ir is None:
                continue
            name, tick = label.rsplit(" ", 1)
            if name not in ticks:
                ticks[name] = []
                order.append(name)
            ticks[name].append((int(tick), ir))
    if not ticks:
        print("no per-tick dumps found", file=sys.stderr)
        return 1
    print(f"{'scenario':44} {'ticks':>5} {'average':>8} {'worst':>8} {'at tick':>7} {'worst/avg':>9}")
    overall = (0, "", 0)
    for name in order:
        rows = sorted(ticks[name])
        average = sum(ir for _, ir in rows) / len(rows)
        worst_tick, worst = max(rows, key=lambda r: (r[1], -r[0]))
        print(f"{name:44} {len(rows):5} {average:8.0f} {worst:8} {worst_tick:7} {worst / average:9.2f}")
        if worst > overall[0]:
            overall = (worst, name, worst_tick)
    print(f"worst tick of all: {overall[0]} instructions ({overall[1]}, tick {overall[2]})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
