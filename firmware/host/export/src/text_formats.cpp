// Live Link Face CSV, ARKit JSON and Oculus viseme CSV (formats.hpp).
#include <cstdio>

#include "mien/exporter/arkit.hpp"
#include "mien/exporter/formats.hpp"
#include "mien/exporter/oculus.hpp"
#include "number_text.hpp"

namespace mien::exporter {
namespace {

using detail::append_number;
using detail::append_weight;

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// HH:MM:SS:FF.mmm for a tick at tick_hz.
std::string timecode(Tick tick, int tick_hz) {
  const Tick hz = static_cast<Tick>(tick_hz);
  const Tick seconds = tick / hz;
  const Tick frame = tick % hz;
  char buf[48];
  std::snprintf(buf, sizeof buf, "%02u:%02u:%02u:%02u.000", static_cast<unsigned>(seconds / 3600),
                static_cast<unsigned>(seconds / 60 % 60), static_cast<unsigned>(seconds % 60),
                static_cast<unsigned>(frame));
  return buf;
}

void append_angles(std::string& out, const std::array<float, 3>& a) {
  out += '[';
  for (std::size_t i = 0; i < 3; ++i) {
    if (i) out += ',';
    append_weight(out, a[i]);
  }
  out += ']';
}

}  // namespace

std::optional<Format> format_from_name(std::string_view name, std::string_view output_path) {
  static_assert(kFormatNames.size() == 4, "a name per format");
  if (name == kFormatNames[0]) return Format::livelink_csv;
  if (name == kFormatNames[1]) return Format::arkit_json;
  if (name == kFormatNames[2]) return ends_with(output_path, ".glb") ? Format::glb : Format::gltf;
  if (name == kFormatNames[3]) return Format::oculus_visemes;
  return std::nullopt;
}

std::string livelink_csv_header() {
  std::string h = "Timecode,BlendShapeCount";
  for (std::size_t i = 0; i < kBlendshapeCount; ++i) (h += ',') += livelink_name(i);
  h += ",HeadYaw,HeadPitch,HeadRoll,LeftEyeYaw,LeftEyePitch,LeftEyeRoll,RightEyeYaw,RightEyePitch,RightEyeRoll";
  return h;
}

std::string livelink_csv(std::span<const Frame> frames, int tick_hz) {
  constexpr int kValueCount = static_cast<int>(kBlendshapeCount) + 9;  // 61: Live Link's BlendShapeCount
  std::string out = livelink_csv_header() + '\n';
  out.reserve(frames.size() * 400);
  for (const Frame& f : frames) {
    const ArkitFrame a = to_arkit(f, tick_hz);
    out += timecode(f.tick, tick_hz);
    out += ',';
    out += std::to_string(kValueCount);
    for (float w : a.weight) append_weight(out += ',', w);
    for (float v : a.head) append_weight(out += ',', v);
    for (float v : a.left_eye) append_weight(out += ',', v);
    for (float v : a.right_eye) append_weight(out += ',', v);
    out += '\n';
  }
  return out;
}

std::string arkit_json(std::span<const Frame> frames, int tick_hz) {
  std::string out = "{\"format\":\"mien-arkit\",\"version\":1,\"frameRate\":" + std::to_string(tick_hz) +
                    ",\n\"angles\":\"radians; yaw towards the character's left, pitch up, roll top to the left\"," +
                    "\n\"blendShapeNames\":[";
  for (std::size_t i = 0; i < kBlendshapeCount; ++i) {
    if (i) out += ',';
    ((out += '"') += arkit_name(i)) += '"';
  }
  out += "],\n\"frames\":[";
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const ArkitFrame a = to_arkit(frames[k], tick_hz);
    out += k ? ",\n{" : "\n{";
    out += "\"time\":";
    append_number(out, a.time_s);
    out += ",\"blendShapes\":{";
    for (std::size_t i = 0; i < kBlendshapeCount; ++i) {
      if (i) out += ',';
      ((out += '"') += arkit_name(i)) += "\":";
      append_weight(out, a.weight[i]);
    }
    out += "},\"head\":";
    append_angles(out, a.head);
    out += ",\"leftEye\":";
    append_angles(out, a.left_eye);
    out += ",\"rightEye\":";
    append_angles(out, a.right_eye);
    out += '}';
  }
  out += "\n]}\n";
  return out;
}

std::string oculus_visemes_csv(std::span<const Frame> frames, int tick_hz) {
  std::string out = "time";
  for (std::size_t v = 0; v < kOculusVisemeCount; ++v) (out += ',') += oculus_viseme_name(v);
  out += '\n';
  for (const Frame& f : frames) {
    append_number(out, tick_hz > 0 ? static_cast<double>(f.tick) / tick_hz : 0.0);
    for (float w : oculus_visemes(f)) append_weight(out += ',', w);
    out += '\n';
  }
  return out;
}

std::string write_format(Format format, std::span<const Frame> frames, int tick_hz) {
  switch (format) {
    case Format::livelink_csv: return livelink_csv(frames, tick_hz);
    case Format::arkit_json: return arkit_json(frames, tick_hz);
    case Format::gltf: return gltf(frames, tick_hz, builtin_face_plate(), false);
    case Format::glb: return gltf(frames, tick_hz, builtin_face_plate(), true);
    case Format::oculus_visemes: return oculus_visemes_csv(frames, tick_hz);
  }
  return {};
}

}  // namespace mien::exporter
