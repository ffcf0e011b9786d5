#!/usr/bin/env python3
"""docs/images/emotion-levels.svg from mien_emotion_levels' TSV:
   build/host/bin/mien_emotion_levels | python3 tests/support/tools/plot_emotion_levels.py > docs/images/emotion-levels.svg
One small chart per emotion: each muscle's level against the intensity."""
import sys
from collections import defaultdict

rows = [l.rstrip("\n").split("\t") for l in sys.stdin][1:]
data = defaultdict(lambda: defaultdict(list))
for x, emotion, param, level in rows:
    data[emotion][param].append((float(x), float(level)))
colours = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"]
W, H, PAD = 300, 190, 36
out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="10">' % (3 * W, 2 * (H + 70))]
for i, emotion in enumerate(["happiness", "sadness", "surprise", "fear", "anger", "disgust"]):
    ox, oy = (i % 3) * W, (i // 3) * (H + 70)
    out.append('<text x="%d" y="%d" font-size="13" font-weight="bold">%s</text>' % (ox + PAD, oy + 14, emotion))
    x0, y0, x1, y1 = ox + PAD, oy + 20, ox + W - 10, oy + H
    out.append('<rect x="%d" y="%d" width="%d" height="%d" fill="none" stroke="#999"/>' % (x0, y0, x1 - x0, y1 - y0))
    for v in (0, 0.25, 0.5, 0.75, 1):
        X = x0 + v * (x1 - x0)
        out.append('<text x="%.1f" y="%d" text-anchor="middle">%g</text>' % (X, y1 + 12, v))
        Y = y1 - v * (y1 - y0)
        out.append('<text x="%d" y="%.1f" text-anchor="end">%g</text>' % (x0 - 3, Y + 3, v))
    out.append('<text x="%d" y="%d" text-anchor="middle">intensity</text>' % ((x0 + x1) / 2, y1 + 24))
    used = [(p, pts) for p, pts in sorted(data[emotion].items()) if max(l for _, l in pts) > 0]
    for k, (param, pts) in enumerate(used):
        c = colours[k % len(colours)]
        path = " ".join("%s%.1f,%.1f" % ("M" if j == 0 else "L", x0 + x * (x1 - x0), y1 - l * (y1 - y0)) for j, (x, l) in enumerate(pts))
        out.append('<path d="%s" fill="none" stroke="%s" stroke-width="1.6"/>' % (path, c))
        out.append('<text x="%d" y="%d" fill="%s">%s</text>' % (x0 + (k % 2) * 130, y1 + 36 + (k // 2) * 11, c, param.replace("_l", "")))
out.append("</svg>")
print("\n".join(out))
