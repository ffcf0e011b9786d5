#!/usr/bin/env python3
"""`mien export --format gltf` carries the simulator's face: the Khronos glTF
validator (npm gltf-validator) finds no error or warning in the .gltf and the
.glb, and three.js's GLTFLoader (under node) loads the face, both eyes and
both rows of teeth as their own meshes, each with the 52 ARKit targets by
name, the targets moving what their blendshapes name, and an AnimationMixer
reads back the weights `mien export --format arkit-json` wrote.

The node packages come from scripts/setup-deps (npm ci in
tests/firmware/cli/gltf_node); without node or them the test fails and says
to run it. Prints 'N passed, N failed' and exits non-zero on any failure."""
import json
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
import mien_cli  # noqa: E402

NODE_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "gltf_node")
PARTS = ("face", "eye_l", "eye_r", "teeth_upper", "teeth_lower")
SCRIPT = ('<MOVEMENT channel="emotion" time="0.1" duration="1.5" zygomatic_major_l="0.8" masseter="0.6"/>\n'
          '<MOVEMENT channel="gaze" time="0.3" duration="1" eye_yaw="0.7"/>\n'
          '<MOVEMENT channel="emotion" time="1.8" duration="1" orbicularis_oris_pressor="0.9"/>\n')


def node_checks_missing():
    if shutil.which("node") is None:
        return "node is not on PATH"
    for pkg in ("gltf-validator", "three"):
        if not os.path.isdir(os.path.join(NODE_DIR, "node_modules", pkg)):
            return "%s is not installed in %s" % (pkg, NODE_DIR)
    return None


def main():
    args = mien_cli.arguments()
    run = mien_cli.Mien(args)
    check = mien_cli.Checks()
    missing = node_checks_missing()
    if missing:
        check("node and the glTF checks are installed", False, missing + ": run scripts/setup-deps")
        return check.report()

    with tempfile.TemporaryDirectory() as tmp:
        script = mien_cli.write(os.path.join(tmp, "take.xml"), SCRIPT)
        jout = os.path.join(tmp, "take.json")
        r = run("export", script, "--format", "arkit-json", "-o", jout)
        check("arkit-json: exit 0", r.returncode == 0, r.stderr.decode()[:300])
        frames = json.load(open(jout))["frames"]
        # Keyframe times and the halfway points between them (LINEAR).
        picks = [0, 15, 40, 77, 120, 200, len(frames) - 1]
        times = [frames[k]["time"] for k in picks] + [(frames[40]["time"] + frames[41]["time"]) / 2]
        names = list(frames[0]["blendShapes"].keys())
        for ext in ("gltf", "glb"):
            out = os.path.join(tmp, "take." + ext)
            r = run("export", script, "--format", "gltf", "-o", out)
            check("%s: exit 0, nothing on stdout" % ext, r.returncode == 0 and r.stdout == b"", r.stderr.decode()[:300])
            p = subprocess.run(["node", os.path.join(NODE_DIR, "check_gltf.mjs"), out, ",".join(map(str, times))],
                               capture_output=True, text=True, timeout=300, cwd=NODE_DIR)
            check("%s: node ran the checks" % ext, p.returncode == 0, p.stderr[-600:])
            if p.returncode != 0:
                continue
            res = json.loads(p.stdout)
            v = res["validator"]
            check("%s: validator: no error, no warning" % ext, v["errors"] == 0 and v["warnings"] == 0,
                  "; ".join(v["messages"][:8]))
            nodes = res["three"]["nodes"]
            check("%s: three.js: the face, two eyes and two rows of teeth" % ext, sorted(nodes) == sorted(PARTS),
                  str(sorted(nodes)))
            if sorted(nodes) != sorted(PARTS):
                continue
            check("%s: three.js: 52 targets by ARKit name on every part" % ext,
                  all(nodes[n]["targets"] == names for n in PARTS))
            check("%s: the face is the simulator's mesh (> 10,000 vertices)" % ext, nodes["face"]["vertices"] > 10000,
                  str(nodes["face"]["vertices"]))
            moved = {n: nodes[n]["moved"] for n in PARTS}
            mm = 0.001
            check("%s: jawOpen moves the lower teeth and the face, not the upper teeth or the eyes" % ext,
                  moved["teeth_lower"]["jawOpen"] > 2 * mm and moved["face"]["jawOpen"] > 2 * mm
                  and moved["teeth_upper"]["jawOpen"] == 0 and moved["eye_l"]["jawOpen"] == 0, str(moved["teeth_lower"]["jawOpen"]))
            check("%s: eyeLookOutLeft turns the left eye only" % ext,
                  moved["eye_l"]["eyeLookOutLeft"] > 1 * mm and moved["eye_r"]["eyeLookOutLeft"] == 0
                  and moved["eye_r"]["eyeLookInRight"] > 1 * mm and moved["eye_l"]["eyeLookInRight"] == 0)
            check("%s: mouthSmileLeft, eyeBlinkRight, browInnerUp move the face" % ext,
                  all(moved["face"][b] > 1 * mm for b in ("mouthSmileLeft", "eyeBlinkRight", "browInnerUp")))
            check("%s: unmapped blendshapes move nothing" % ext,
                  all(moved[n][b] == 0 for n in PARTS for b in ("tongueOut", "cheekPuff", "jawLeft", "mouthRollLower")))
            check("%s: the animation drives every part's weights" % ext,
                  sorted(res["three"]["tracks"]) == sorted(n + ".morphTargetInfluences" for n in PARTS),
                  str(res["three"]["tracks"]))
            worst = 0.0
            for n in PARTS:
                got = res["three"]["weights"][n]
                for i, k in enumerate(picks):
                    want = frames[k]["blendShapes"]
                    worst = max([worst] + [abs(got[i][j] - want[b]) for j, b in enumerate(names)])
                mid = got[len(picks)]
                want = [(frames[40]["blendShapes"][b] + frames[41]["blendShapes"][b]) / 2 for b in names]
                worst = max([worst] + [abs(a - b) for a, b in zip(mid, want)])
            check("%s: three.js's mixer reads back the exported weights (<= 2e-6)" % ext, worst <= 2e-6, "worst %g" % worst)
            smile = names.index("mouthSmileLeft")
            check("%s: the smile is animated" % ext, max(w[smile] for w in res["three"]["weights"]["face"]) > 0.5)
    return check.report()


if __name__ == "__main__":
    sys.exit(main())
