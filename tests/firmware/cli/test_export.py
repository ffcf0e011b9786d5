#!/usr/bin/env python3
"""End-to-end tests of `mien export` and of recorded-speech input errors:
Live Link CSV layout, glTF / GLB structure (accessors, buffer lengths,
animation samplers) and weights read back, output whole or absent, and
TextGrid / Rhubarb problems reported as FILE:LINE:COL: error: with exit 2.
Prints 'N passed, N failed' and exits non-zero on any failure."""
import base64
import json
import os
import re
import shutil
import struct
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "support"))
import mien_cli  # noqa: E402

LIVE_LINK = ("Timecode,BlendShapeCount,EyeBlinkLeft,EyeLookDownLeft,EyeLookInLeft,EyeLookOutLeft,EyeLookUpLeft,"
             "EyeSquintLeft,EyeWideLeft,EyeBlinkRight,EyeLookDownRight,EyeLookInRight,EyeLookOutRight,EyeLookUpRight,"
             "EyeSquintRight,EyeWideRight,JawForward,JawRight,JawLeft,JawOpen,MouthClose,MouthFunnel,MouthPucker,"
             "MouthRight,MouthLeft,MouthSmileLeft,MouthSmileRight,MouthFrownLeft,MouthFrownRight,MouthDimpleLeft,"
             "MouthDimpleRight,MouthStretchLeft,MouthStretchRight,MouthRollLower,MouthRollUpper,MouthShrugLower,"
             "MouthShrugUpper,MouthPressLeft,MouthPressRight,MouthLowerDownLeft,MouthLowerDownRight,MouthUpperUpLeft,"
             "MouthUpperUpRight,BrowDownLeft,BrowDownRight,BrowInnerUp,BrowOuterUpLeft,BrowOuterUpRight,CheekPuff,"
             "CheekSquintLeft,CheekSquintRight,NoseSneerLeft,NoseSneerRight,TongueOut,HeadYaw,HeadPitch,HeadRoll,"
             "LeftEyeYaw,LeftEyePitch,LeftEyeRoll,RightEyeYaw,RightEyePitch,RightEyeRoll")

SCRIPT = ('<PHONEME time="0.2" textgrid="mfa3_english_ipa.TextGrid"/>\n'
          '<MOVEMENT channel="emotion" time="0.1" duration="2" zygomatic_major_l="0.6" zygomatic_major_r="0.6"/>\n')

COMPONENT_SIZE = {5126: 4, 5123: 2, 5125: 4, 5121: 1}
TYPE_SIZE = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}


def f32(x):
    """x rounded to float32, as glTF readers hold min/max."""
    return struct.unpack("<f", struct.pack("<f", x))[0]


def validate_gltf(doc, bin_data, check):
    """Structural checks of a glTF 2.0 document; returns the animation's (times, weights)."""
    check("gltf: asset version 2.0", doc.get("asset", {}).get("version") == "2.0")
    buffers = doc["buffers"]
    check("gltf: one buffer of the declared length", len(buffers) == 1 and buffers[0]["byteLength"] <= len(bin_data)
          and len(bin_data) - buffers[0]["byteLength"] < 4, "%d vs %d" % (buffers[0]["byteLength"], len(bin_data)))
    ok = True
    for v in doc["bufferViews"]:
        ok = ok and v["buffer"] == 0 and v["byteOffset"] % 4 == 0 and v["byteOffset"] + v["byteLength"] <= buffers[0]["byteLength"]
    check("gltf: buffer views inside the buffer, 4-byte aligned", ok)
    ok = True
    for a in doc["accessors"]:
        ok = ok and a["count"] >= 1 and a.get("byteOffset", 0) == 0
        if "bufferView" in a:  # else zeros (a target that does not move the mesh), maybe with sparse entries
            need = a["count"] * COMPONENT_SIZE[a["componentType"]] * TYPE_SIZE[a["type"]]
            ok = ok and need <= doc["bufferViews"][a["bufferView"]]["byteLength"]
        sp = a.get("sparse")
        if sp:
            ok = ok and 1 <= sp["count"] <= a["count"] and sp["count"] * COMPONENT_SIZE[sp["indices"]["componentType"]] \
                <= doc["bufferViews"][sp["indices"]["bufferView"]]["byteLength"] \
                and sp["count"] * 12 <= doc["bufferViews"][sp["values"]["bufferView"]]["byteLength"]
    check("gltf: every accessor fits its view (dense, sparse or zeros)", ok)

    def read(i):
        a = doc["accessors"][i]
        v = doc["bufferViews"][a["bufferView"]]
        n = a["count"] * TYPE_SIZE[a["type"]]
        fmt = {5126: "f", 5123: "H"}[a["componentType"]]
        return list(struct.unpack_from("<%d%s" % (n, fmt), bin_data, v["byteOffset"]))

    mesh = doc["meshes"][0]
    prim = mesh["primitives"][0]
    names = mesh["extras"]["targetNames"]
    check("gltf: 52 morph targets named in mesh.extras.targetNames", len(prim["targets"]) == 52 and len(names) == 52
          and names[0] == "eyeBlinkLeft" and names[-1] == "tongueOut" and len(mesh["weights"]) == 52)
    pos = doc["accessors"][prim["attributes"]["POSITION"]]
    vertices = pos["count"]
    ok = all(doc["accessors"][t["POSITION"]]["count"] == vertices and "min" in doc["accessors"][t["POSITION"]]
             for t in prim["targets"]) and "min" in pos and "max" in pos
    check("gltf: targets have as many vertices as the mesh, with min/max", ok)
    indices = read(prim["indices"])
    check("gltf: triangle indices in range", len(indices) % 3 == 0 and max(indices) < vertices)
    xyz = read(prim["attributes"]["POSITION"])
    ok = all(f32(pos["min"][k]) <= xyz[i + k] <= f32(pos["max"][k]) for i in range(0, len(xyz), 3) for k in range(3))
    check("gltf: POSITION min/max bound the data", ok)
    anim = doc["animations"][0]
    ch = anim["channels"][0]
    sampler = anim["samplers"][ch["sampler"]]
    check("gltf: animation channel drives node 0's weights", ch["target"] == {"node": 0, "path": "weights"}
          and doc["nodes"][0]["mesh"] == 0)
    times = read(sampler["input"])
    weights = read(sampler["output"])
    ia = doc["accessors"][sampler["input"]]
    check("gltf: sampler input has min/max and increases",
          f32(ia["min"][0]) == times[0] and f32(ia["max"][0]) == times[-1]
          and all(b > a for a, b in zip(times, times[1:])))
    check("gltf: 52 weights per keyframe, LINEAR", sampler["interpolation"] == "LINEAR"
          and len(weights) == 52 * len(times))
    return times, weights, names


def main():
    args = mien_cli.arguments("data")
    run = mien_cli.Mien(args)
    check = mien_cli.Checks()

    with tempfile.TemporaryDirectory() as tmp:
        for f in ("mfa3_english_ipa.TextGrid", "bob_me_wow.json", "bob_me_wow.tsv"):
            shutil.copy(os.path.join(args.data, f), tmp)
        script = mien_cli.write(os.path.join(tmp, "take.xml"), SCRIPT)
        frames = run("frames", script).stdout.decode().splitlines()
        n_frames = len(frames) - 1

        # Live Link Face CSV.
        out = os.path.join(tmp, "take.csv")
        r = run("export", script, "--format", "livelink-csv", "-o", out)
        check("livelink: exit 0, nothing on stdout", r.returncode == 0 and r.stdout == b"", r.stderr.decode()[:300])
        rows = open(out).read().splitlines() if os.path.exists(out) else [""]
        check("livelink: exact header", rows[0] == LIVE_LINK, rows[0][:200])
        check("livelink: one row per frame", len(rows) - 1 == n_frames, "%d rows, %d frames" % (len(rows) - 1, n_frames))
        cells = [row.split(",") for row in rows[1:]]
        check("livelink: 61 values a row (BlendShapeCount 61)", all(len(c) == 63 and c[1] == "61" for c in cells))
        tc = [c[0] for c in cells]
        good = all(re.fullmatch(r"\d\d:\d\d:\d\d:\d\d\.\d\d\d", t) for t in tc)
        secs = [int(t[0:2]) * 3600 + int(t[3:5]) * 60 + int(t[6:8]) + int(t[9:11]) / 100 for t in tc] if good else []
        check("livelink: timecodes HH:MM:SS:FF.mmm, increasing", good and all(b > a for a, b in zip(secs, secs[1:])))
        jaw = LIVE_LINK.split(",").index("JawOpen")
        masseter = frames[0].split(",").index("masseter")
        check("livelink: JawOpen is masseter in every frame",
              all(abs(float(c[jaw]) - float(f.split(",")[masseter])) < 2e-6 for c, f in zip(cells, frames[1:]))
              and max(float(c[jaw]) for c in cells) > 0.3)
        check("livelink: no .partial left", not os.path.exists(out + ".partial"))

        # ARKit JSON: the reference weights for the glTF.
        jout = os.path.join(tmp, "take.json")
        r = run("export", script, "--format", "arkit-json", "-o", jout)
        check("arkit-json: exit 0", r.returncode == 0, r.stderr.decode()[:300])
        aj = json.load(open(jout))
        check("arkit-json: one entry per frame, 52 names", len(aj["frames"]) == n_frames
              and all(len(fr["blendShapes"]) == 52 for fr in aj["frames"]) and aj["frameRate"] == 100)

        # glTF, embedded and binary.
        for ext in ("gltf", "glb"):
            gout = os.path.join(tmp, "take." + ext)
            r = run("export", script, "--format", "gltf", "-o", gout)
            check("%s: exit 0" % ext, r.returncode == 0, r.stderr.decode()[:300])
            data = open(gout, "rb").read()
            if ext == "gltf":
                doc = json.loads(data)
                uri = doc["buffers"][0]["uri"]
                check("gltf: buffer embedded as a base64 data: URI", uri.startswith("data:application/octet-stream;base64,"))
                bin_data = base64.b64decode(uri.split(",", 1)[1])
            else:
                magic, version, length = struct.unpack_from("<III", data, 0)
                jlen, jtype = struct.unpack_from("<II", data, 12)
                blen, btype = struct.unpack_from("<II", data, 20 + jlen)
                check("glb: header, JSON and BIN chunks", magic == 0x46546C67 and version == 2 and length == len(data)
                      and jtype == 0x4E4F534A and btype == 0x004E4942 and jlen % 4 == 0 and blen % 4 == 0
                      and 28 + jlen + blen == len(data))
                doc = json.loads(data[20:20 + jlen])
                check("glb: buffer without uri", "uri" not in doc["buffers"][0])
                bin_data = data[28 + jlen:28 + jlen + blen]
            times, weights, names = validate_gltf(doc, bin_data, check)
            check("%s: one keyframe per frame at the frame times" % ext, len(times) == n_frames
                  and all(abs(t - k / 100) < 1e-6 for k, t in enumerate(times)))
            worst = max(abs(weights[k * 52 + i] - aj["frames"][k]["blendShapes"][names[i]])
                        for k in range(len(times)) for i in range(52))
            check("%s: weights read back as exported (<= 1e-6)" % ext, worst <= 1.01e-6, "worst %g" % worst)

        # Oculus visemes.
        oout = os.path.join(tmp, "take.visemes.csv")
        r = run("export", script, "--format", "oculus-visemes", "-o", oout)
        rows = open(oout).read().splitlines() if r.returncode == 0 else [""]
        check("oculus: header and one row per frame", rows[0] == "time,sil,PP,FF,TH,DD,kk,CH,SS,nn,RR,aa,E,ih,oh,ou"
              and len(rows) - 1 == n_frames, r.stderr.decode()[:200])

        # Rhubarb input exports too.
        rh = mien_cli.write(os.path.join(tmp, "rhubarb.xml"), '<PHONEME time="0" rhubarb="bob_me_wow.tsv"/>\n')
        r = run("export", rh, "--format", "livelink-csv", "-o", os.path.join(tmp, "rh.csv"))
        check("rhubarb: exports", r.returncode == 0, r.stderr.decode()[:300])

        # Bad input: FILE:LINE:COL: error:, exit 2, nothing on stdout, no file.
        def bad(name, files, markup, want_file, line, col, pattern):
            for fname, text in files.items():
                mien_cli.write(os.path.join(tmp, fname), text)
            path = mien_cli.write(os.path.join(tmp, name + ".xml"), markup)
            where = os.path.join(tmp, want_file) if want_file else path
            glb = os.path.join(tmp, name + ".glb")
            for argv in (["frames", path], ["export", path, "--format", "gltf", "-o", glb]):
                good, detail = mien_cli.bad_input(run(*argv), where, line, col, pattern, count=1)
                check("bad input %s (%s)" % (name, argv[0]), good and mien_cli.no_output(glb), detail)

        tg = open(os.path.join(args.data, "mfa3_english_ipa.TextGrid")).read()
        lines = tg.splitlines()
        k = next(i for i, l in enumerate(lines) if 'text = "aj"' in l)
        bad("unknown-label", {"unknown.TextGrid": tg.replace('text = "aj"', 'text = "a€"')},
            '<PHONEME time="0" textgrid="unknown.TextGrid"/>\n', "unknown.TextGrid", k + 1, 20,
            r'unknown phone label "a€".*read by the PHONEME at .*unknown-label.xml:1:1')
        k = next(i for i, l in enumerate(lines) if "xmax = 0.39 " in l)
        bad("broken-textgrid", {"broken.TextGrid": tg.replace("xmax = 0.39 ", "xmax = 0.3.9 ", 1)},
            '<PHONEME time="0" textgrid="broken.TextGrid"/>\n', "broken.TextGrid", k + 1, 20, r"malformed number")
        bad("truncated-textgrid", {"cut.TextGrid": 'File type = "ooTextFile"\nObject class = "TextGrid"\n\nxmin = zero\n'},
            '<PHONEME time="0" textgrid="cut.TextGrid"/>\n', "cut.TextGrid", 4, 8, r"malformed number for xmin")
        bad("utf16-unknown-label", {"u16.TextGrid": b"\xff\xfe" + tg.replace('text = "aj"', 'text = "ʬ"').encode("utf-16-le")},
            '<PHONEME time="0" textgrid="u16.TextGrid"/>\n', "u16.TextGrid",
            next(i for i, l in enumerate(lines) if 'text = "aj"' in l) + 1, 20, r'unknown phone label "ʬ"')
        bad("missing-tier", {}, '<PHONEME time="0" textgrid="mfa3_english_ipa.TextGrid" tier="segments"/>\n', None,
            1, 62, r'no tier named "segments".*"utterances", "words", "phones"')
        bad("rhubarb-shape", {"bad.tsv": "0.00\tX\n0.10\tA\n0.20\tZ\n0.30\tX\n"},
            '<PHONEME time="0" rhubarb="bad.tsv"/>\n', "bad.tsv", 3, 6, r'unknown Rhubarb mouth shape "Z"')
        bad("rhubarb-json", {"bad.json": '{"mouthCues": [\n  {"start": 0, "end": 0.5 "value": "A"}\n]}\n'},
            '<PHONEME time="0" rhubarb="bad.json"/>\n', "bad.json", 2, 27, r"expected ',' or '}'")
        bad("rhubarb-missing", {}, '<PHONEME time="0" rhubarb="nope.json"/>\n', None, 1, 28, r"nope.json.*cannot open")
        bad("tier-without-textgrid", {}, '<PHONEME time="0" phones="a:100" tier="phones"/>\n', None, 1, 1,
            r"tier= .* goes with textgrid=")

        r = run("export", script, "--format", "fbx", "-o", os.path.join(tmp, "x.fbx"))
        check("unknown format: exit 2, no file", r.returncode == 2 and not os.path.exists(os.path.join(tmp, "x.fbx")),
              r.stderr.decode()[:200])
        r = run("export", script, "--format", "livelink-csv", "-o", os.path.join(tmp, "no-such-dir", "x.csv"))
        check("unwritable output: exit 1", r.returncode == 1 and b"cannot write" in r.stderr, r.stderr.decode()[:200])

    return check.report()


if __name__ == "__main__":
    sys.exit(main())
