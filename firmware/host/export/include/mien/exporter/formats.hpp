// mien's frames in the formats animation tools read (docs/export.md).
//
// Every writer takes the frames `mien frames` writes (one per tick, from
// tick 0) and the tick rate, and returns the whole file as bytes; the CLI
// writes it to OUT.partial and renames it, so a file is whole or absent.
#pragma once
#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "mien/engine/engine.hpp"
#include "mien/exporter/morph_mesh.hpp"

namespace mien::exporter {

enum class Format { livelink_csv, arkit_json, gltf, glb, oculus_visemes };

// "livelink-csv", "arkit-json", "gltf", "oculus-visemes"; gltf is written
// binary (.glb) when the output's name ends in ".glb".
std::optional<Format> format_from_name(std::string_view name, std::string_view output_path);
// The names format_from_name accepts (one list for parsing, help and errors).
inline constexpr std::array<std::string_view, 4> kFormatNames = {"livelink-csv", "arkit-json", "gltf",
                                                                 "oculus-visemes"};

// Live Link Face CSV: Timecode,BlendShapeCount, the 52 blendshapes
// (PascalCase, ARKit order), HeadYaw,HeadPitch,HeadRoll, LeftEyeYaw,
// LeftEyePitch,LeftEyeRoll, RightEyeYaw,RightEyePitch,RightEyeRoll; one row
// per frame. Timecode HH:MM:SS:FF.mmm with FF the frame within the second
// at the tick rate (mmm, the sub-frame, is 000: ticks are whole frames).
std::string livelink_csv(std::span<const Frame> frames, int tick_hz);
// The CSV header line (without the newline).
std::string livelink_csv_header();

// {"format": "mien-arkit", "version": 1, "frameRate": HZ, "blendShapeNames": [...],
//  "frames": [{"time": S, "blendShapes": {"eyeBlinkLeft": W, ...},
//              "head": [yaw, pitch, roll], "leftEye": [...], "rightEye": [...]}]}
std::string arkit_json(std::span<const Frame> frames, int tick_hz);

// glTF 2.0: mesh (with mesh.extras.targetNames = the 52 camelCase names),
// one node, one animation whose LINEAR sampler drives the node's "weights"
// at every frame time. binary: a .glb; else a .gltf with the buffer embedded
// as a data: URI.
std::string gltf(std::span<const Frame> frames, int tick_hz, const MorphMesh& mesh, bool binary);
// The same with several meshes, one node each (node i = meshes[i]); the
// animation drives every node's weights from one sampler.
std::string gltf(std::span<const Frame> frames, int tick_hz, std::span<const MorphMesh> meshes, bool binary);

// CSV: time, then the 15 Oculus viseme weights (sil PP FF TH DD kk CH SS nn
// RR aa E ih oh ou), one row per frame; each row sums to 1.
std::string oculus_visemes_csv(std::span<const Frame> frames, int tick_hz);

// The one to call: format -> bytes (gltf/glb with the built-in mesh).
std::string write_format(Format format, std::span<const Frame> frames, int tick_hz);

}  // namespace mien::exporter
