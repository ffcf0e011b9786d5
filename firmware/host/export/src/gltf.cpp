// glTF 2.0 writer: a morph-target mesh and an animation of its weights.
//
// Layout of the one buffer (every view starts at a multiple of 4, as
// glTF requires for float data):
//   positions (VEC3 float), triangle indices (SCALAR ushort, padded to 4),
//   52 morph targets (VEC3 float each), animation times (SCALAR float),
//   animation weights (SCALAR float, 52 per frame, frame-major: the order
//   glTF's "weights" path reads them).
// .gltf embeds the buffer as a base64 data: URI; .glb puts it in the BIN chunk.
#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>

#include "mien/exporter/arkit.hpp"
#include "mien/exporter/formats.hpp"
#include "number_text.hpp"

namespace mien::exporter {
namespace {

using detail::append_number;

constexpr int kFloat = 5126;         // GL_FLOAT
constexpr int kUnsignedShort = 5123;  // GL_UNSIGNED_SHORT
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

class Bytes {
 public:
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) data.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
  }
  void u16(std::uint16_t v) {
    data.push_back(static_cast<char>(v & 0xFFu));
    data.push_back(static_cast<char>(v >> 8));
  }
  void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
  void pad4(char fill) {
    while (data.size() % 4 != 0) data.push_back(fill);
  }
  std::string data;  // little-endian, as glTF requires
};

struct View {
  std::size_t offset, length;
  int target;  // 0: none (animation data)
};

struct Accessor {
  std::size_t view;
  int component;
  std::size_t count;
  const char* type;
  std::string min, max;  // JSON arrays, or empty
};

std::string vec3_bound(const std::vector<std::array<float, 3>>& v, bool want_max) {
  std::array<float, 3> b{0, 0, 0};
  if (!v.empty()) b = v.front();
  for (const auto& p : v)
    for (std::size_t k = 0; k < 3; ++k) b[k] = want_max ? std::max(b[k], p[k]) : std::min(b[k], p[k]);
  std::string s = "[";
  for (std::size_t k = 0; k < 3; ++k) {
    if (k) s += ',';
    append_number(s, b[k]);
  }
  return s + "]";
}

std::string base64(const std::string& in) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const std::uint32_t n = (static_cast<std::uint32_t>(static_cast<unsigned char>(in[i])) << 16) |
                            (static_cast<std::uint32_t>(static_cast<unsigned char>(in[i + 1])) << 8) |
                            static_cast<unsigned char>(in[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out.push_back(kAlphabet[(n >> s) & 63u]);
  }
  const std::size_t rest = in.size() - i;
  if (rest > 0) {
    std::uint32_t n = static_cast<std::uint32_t>(static_cast<unsigned char>(in[i])) << 16;
    if (rest == 2) n |= static_cast<std::uint32_t>(static_cast<unsigned char>(in[i + 1])) << 8;
    out.push_back(kAlphabet[(n >> 18) & 63u]);
    out.push_back(kAlphabet[(n >> 12) & 63u]);
    out.push_back(rest == 2 ? kAlphabet[(n >> 6) & 63u] : '=');
    out.push_back('=');
  }
  return out;
}

// The one buffer and what glTF says of it: its views and accessors.
struct Buffer {
  Bytes bin;
  std::vector<View> views;
  std::vector<Accessor> accessors;

  std::size_t begin_view() const { return bin.data.size(); }
  // Closes the view that began at start (target 0: animation data), padded to 4.
  std::size_t end_view(std::size_t start, int target) {
    views.push_back({start, bin.data.size() - start, target});
    bin.pad4('\0');
    return views.size() - 1;
  }
};

// Positions, triangle indices, one VEC3 accessor per morph target.
void add_mesh(const MorphMesh& mesh, Buffer& b) {
  std::size_t start = b.begin_view();
  for (const auto& p : mesh.positions)
    for (float c : p) b.bin.f32(c);
  b.accessors.push_back({b.end_view(start, kArrayBuffer), kFloat, mesh.positions.size(), "VEC3",
                         vec3_bound(mesh.positions, false), vec3_bound(mesh.positions, true)});
  start = b.begin_view();
  for (std::uint16_t i : mesh.triangles) b.bin.u16(i);
  b.accessors.push_back(
      {b.end_view(start, kElementArrayBuffer), kUnsignedShort, mesh.triangles.size(), "SCALAR", {}, {}});
  for (const auto& target : mesh.targets) {
    start = b.begin_view();
    for (const auto& d : target)
      for (float c : d) b.bin.f32(c);
    b.accessors.push_back({b.end_view(start, kArrayBuffer), kFloat, target.size(), "VEC3", vec3_bound(target, false),
                           vec3_bound(target, true)});
  }
}

// The animation's times (s) and weights (frame-major). glTF accessors hold
// at least one element: none without frames.
void add_animation(std::span<const Frame> frames, int tick_hz, Buffer& b) {
  if (frames.empty()) return;
  std::size_t start = b.begin_view();
  float t_min = 0, t_max = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const float t = static_cast<float>(tick_hz > 0 ? static_cast<double>(frames[k].tick) / tick_hz : 0.0);
    if (k == 0) t_min = t;
    t_max = std::max(t_max, t);
    b.bin.f32(t);
  }
  std::string tmin = "[", tmax = "[";
  append_number(tmin, t_min);
  append_number(tmax, t_max);
  b.accessors.push_back({b.end_view(start, 0), kFloat, frames.size(), "SCALAR", tmin + "]", tmax + "]"});
  start = b.begin_view();
  for (const Frame& f : frames)
    for (float w : to_arkit(f, tick_hz).weight) b.bin.f32(w);
  b.accessors.push_back({b.end_view(start, 0), kFloat, frames.size() * kBlendshapeCount, "SCALAR", {}, {}});
}

// The scene, node, mesh (its 52 targets named as ARKit does) and animation.
std::string scene_json(const MorphMesh& mesh, bool animated, std::size_t first_anim) {
  std::string j = "{\"asset\":{\"version\":\"2.0\",\"generator\":\"mien export\"},\"scene\":0,"
                  "\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"name\":\"" + mesh.name + "\",\"mesh\":0}],";
  j += "\"meshes\":[{\"name\":\"" + mesh.name + "\",\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1,"
       "\"mode\":4,\"targets\":[";
  for (std::size_t i = 0; i < kBlendshapeCount; ++i) {
    if (i) j += ',';
    j += "{\"POSITION\":" + std::to_string(2 + i) + "}";
  }
  j += "]}],\"weights\":[";
  for (std::size_t i = 0; i < kBlendshapeCount; ++i) j += i ? ",0" : "0";
  j += "],\"extras\":{\"targetNames\":[";
  for (std::size_t i = 0; i < kBlendshapeCount; ++i) {
    if (i) j += ',';
    ((j += '"') += arkit_name(i)) += '"';
  }
  j += "]}}],";
  if (animated) {
    j += "\"animations\":[{\"name\":\"mien\",\"samplers\":[{\"input\":" + std::to_string(first_anim) +
         ",\"output\":" + std::to_string(first_anim + 1) +
         ",\"interpolation\":\"LINEAR\"}],\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"weights\"}}]}],";
  }
  return j;
}

// The buffer, its views and accessors, closing the JSON scene_json opened.
void append_buffer_json(const Buffer& b, bool binary, std::string& j) {
  j += "\"buffers\":[{\"byteLength\":" + std::to_string(b.bin.data.size());
  if (!binary) j += ",\"uri\":\"data:application/octet-stream;base64," + base64(b.bin.data) + "\"";
  j += "}],\"bufferViews\":[";
  for (std::size_t v = 0; v < b.views.size(); ++v) {
    if (v) j += ',';
    j += "{\"buffer\":0,\"byteOffset\":" + std::to_string(b.views[v].offset) +
         ",\"byteLength\":" + std::to_string(b.views[v].length);
    if (b.views[v].target) j += ",\"target\":" + std::to_string(b.views[v].target);
    j += '}';
  }
  j += "],\"accessors\":[";
  for (std::size_t a = 0; a < b.accessors.size(); ++a) {
    const Accessor& x = b.accessors[a];
    if (a) j += ',';
    j += "{\"bufferView\":" + std::to_string(x.view) + ",\"componentType\":" + std::to_string(x.component) +
         ",\"count\":" + std::to_string(x.count) + ",\"type\":\"" + x.type + "\"";
    if (!x.min.empty()) j += ",\"min\":" + x.min + ",\"max\":" + x.max;
    j += '}';
  }
  j += "]}";
}

// GLB: 12-byte header, JSON chunk (padded with spaces), BIN chunk (padded with zeros).
std::string glb(std::string j, Bytes bin) {
  while (j.size() % 4 != 0) j.push_back(' ');
  bin.pad4('\0');
  Bytes out;
  out.u32(0x46546C67u);  // "glTF"
  out.u32(2);
  out.u32(static_cast<std::uint32_t>(12 + 8 + j.size() + 8 + bin.data.size()));
  out.u32(static_cast<std::uint32_t>(j.size()));
  out.u32(0x4E4F534Au);  // "JSON"
  out.data += j;
  out.u32(static_cast<std::uint32_t>(bin.data.size()));
  out.u32(0x004E4942u);  // "BIN"
  out.data += bin.data;
  return out.data;
}

}  // namespace

std::string gltf(std::span<const Frame> frames, int tick_hz, const MorphMesh& mesh, bool binary) {
  Buffer b;
  add_mesh(mesh, b);
  const std::size_t first_anim = b.accessors.size();
  add_animation(frames, tick_hz, b);
  std::string j = scene_json(mesh, !frames.empty(), first_anim);
  append_buffer_json(b, binary, j);
  if (!binary) return j + "\n";
  return glb(std::move(j), std::move(b.bin));
}

}  // namespace mien::exporter
