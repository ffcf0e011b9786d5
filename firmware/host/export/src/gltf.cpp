// glTF 2.0 writer: a morph-target mesh and an animation of its weights.
//
// Layout of the one buffer (every view starts at a multiple of 4, as
// glTF requires for float data), per mesh: positions (VEC3 float), colours
// (VEC3 float, when the mesh has them), triangle indices (SCALAR ushort,
// padded to 4), 52 morph targets (VEC3 float each: dense, or sparse as uint
// indices + values when that is smaller, or no data at all when a target
// does not move the mesh: a glTF accessor without a bufferView is zeros);
// then animation times (SCALAR float) and weights (SCALAR float, 52 per
// frame, frame-major: the order glTF's "weights" path reads them), one
// sampler that drives every node's weights.
// .gltf embeds the buffer as a base64 data: URI; .glb puts it in the BIN chunk.
#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <utility>
#include <vector>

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

constexpr int kUnsignedInt = 5125;    // GL_UNSIGNED_INT
constexpr std::size_t kNoView = static_cast<std::size_t>(-1);

struct Accessor {
  std::size_t view;  // kNoView: zeros (plus the sparse entries, if any)
  int component;
  std::size_t count;
  const char* type;
  std::string min, max;  // JSON arrays, or empty
  std::size_t sparse_count = 0, sparse_indices = kNoView, sparse_values = kNoView;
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


// Buffer views and accessors, appended as the meshes and animation are laid out.
class Layout {
 public:
  std::size_t view(const std::function<void(Bytes&)>& fill, int target) {
    const std::size_t start = bin.data.size();
    fill(bin);
    views.push_back({start, bin.data.size() - start, target});
    bin.pad4('\0');
    return views.size() - 1;
  }
  std::size_t accessor(Accessor a) {
    accessors.push_back(std::move(a));
    return accessors.size() - 1;
  }
  std::size_t vec3(const std::vector<std::array<float, 3>>& v, int target, bool bounds) {
    const std::size_t view_index = view([&](Bytes& b) { for (const auto& p : v) for (float c : p) b.f32(c); }, target);
    return accessor({view_index, kFloat, v.size(), "VEC3", bounds ? vec3_bound(v, false) : "",
                     bounds ? vec3_bound(v, true) : ""});
  }
  // A morph target: zeros without data, sparse when fewer than 3/4 of the
  // vertices move (16 bytes an entry against 12 a vertex), else dense.
  std::size_t target(const std::vector<std::array<float, 3>>& d, std::size_t vertices) {
    if (d.empty()) return accessor({kNoView, kFloat, vertices, "VEC3", "[0,0,0]", "[0,0,0]"});
    std::vector<std::uint32_t> moved;
    for (std::size_t v = 0; v < d.size(); ++v)
      if (d[v][0] != 0 || d[v][1] != 0 || d[v][2] != 0) moved.push_back(static_cast<std::uint32_t>(v));
    if (moved.empty() || moved.size() * 16 >= d.size() * 12) return vec3(d, kArrayBuffer, true);
    Accessor a{kNoView, kFloat, d.size(), "VEC3", vec3_bound(d, false), vec3_bound(d, true)};
    a.sparse_count = moved.size();
    a.sparse_indices = view([&](Bytes& b) { for (std::uint32_t v : moved) b.u32(v); }, 0);
    a.sparse_values = view([&](Bytes& b) { for (std::uint32_t v : moved) for (float c : d[v]) b.f32(c); }, 0);
    return accessor(std::move(a));
  }
  std::string views_json() const {
    std::string j;
    for (std::size_t v = 0; v < views.size(); ++v) {
      if (v) j += ',';
      j += "{\"buffer\":0,\"byteOffset\":" + std::to_string(views[v].offset) +
           ",\"byteLength\":" + std::to_string(views[v].length);
      if (views[v].target) j += ",\"target\":" + std::to_string(views[v].target);
      j += '}';
    }
    return j;
  }
  std::string accessors_json() const {
    std::string j;
    for (std::size_t i = 0; i < accessors.size(); ++i) {
      const Accessor& x = accessors[i];
      if (i) j += ',';
      j += '{';
      if (x.view != kNoView) j += "\"bufferView\":" + std::to_string(x.view) + ',';
      j += "\"componentType\":" + std::to_string(x.component) + ",\"count\":" + std::to_string(x.count) +
           ",\"type\":\"" + x.type + "\"";
      if (!x.min.empty()) j += ",\"min\":" + x.min + ",\"max\":" + x.max;
      if (x.sparse_count) {
        j += ",\"sparse\":{\"count\":" + std::to_string(x.sparse_count) + ",\"indices\":{\"bufferView\":" +
             std::to_string(x.sparse_indices) + ",\"componentType\":" + std::to_string(kUnsignedInt) +
             "},\"values\":{\"bufferView\":" + std::to_string(x.sparse_values) + "}}";
      }
      j += '}';
    }
    return j;
  }

  Bytes bin;
  std::vector<View> views;
  std::vector<Accessor> accessors;
};

// One mesh's data and its "meshes" entry.
std::string mesh_json(Layout& layout, const MorphMesh& mesh) {
  const std::size_t position = layout.vec3(mesh.positions, kArrayBuffer, true);
  std::string attributes = "{\"POSITION\":" + std::to_string(position);
  if (!mesh.colours.empty())
    attributes += ",\"COLOR_0\":" + std::to_string(layout.vec3(mesh.colours, kArrayBuffer, false));
  attributes += '}';
  const std::size_t indices_view =
      layout.view([&](Bytes& b) { for (std::uint16_t i : mesh.triangles) b.u16(i); }, kElementArrayBuffer);
  const std::size_t indices = layout.accessor({indices_view, kUnsignedShort, mesh.triangles.size(), "SCALAR", {}, {}});
  std::string targets;
  for (const auto& target : mesh.targets) {
    if (!targets.empty()) targets += ',';
    targets += "{\"POSITION\":" + std::to_string(layout.target(target, mesh.positions.size())) + "}";
  }
  std::string j = "{\"name\":\"" + mesh.name + "\",\"primitives\":[{\"attributes\":" + attributes +
                  ",\"indices\":" + std::to_string(indices) + ",\"material\":0,\"mode\":4,\"targets\":[" + targets +
                  "]}],\"weights\":[";
  for (std::size_t i = 0; i < kBlendshapeCount; ++i) j += i ? ",0" : "0";
  j += "],\"extras\":{\"targetNames\":[";
  for (std::size_t i = 0; i < kBlendshapeCount; ++i) {
    if (i) j += ',';
    ((j += '"') += arkit_name(i)) += '"';
  }
  return j + "]}}";
}

// The animation's data (times, 52 weights a frame) and its JSON; empty without frames
// (glTF accessors hold at least one element).
std::string animation_json(Layout& layout, std::span<const Frame> frames, int tick_hz, std::size_t nodes) {
  if (frames.empty()) return {};
  float t_min = 0, t_max = 0;
  const std::size_t times_view = layout.view([&](Bytes& b) {
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const float t = static_cast<float>(tick_hz > 0 ? static_cast<double>(frames[k].tick) / tick_hz : 0.0);
      if (k == 0) t_min = t;
      t_max = std::max(t_max, t);
      b.f32(t);
    }
  }, 0);
  std::string tmin = "[", tmax = "[";
  append_number(tmin, t_min);
  append_number(tmax, t_max);
  const std::size_t times = layout.accessor({times_view, kFloat, frames.size(), "SCALAR", tmin + "]", tmax + "]"});
  const std::size_t weights_view = layout.view([&](Bytes& b) {
    for (const Frame& f : frames)
      for (float w : to_arkit(f, tick_hz).weight) b.f32(w);
  }, 0);
  const std::size_t weights = layout.accessor({weights_view, kFloat, frames.size() * kBlendshapeCount, "SCALAR", {}, {}});
  std::string j = "\"animations\":[{\"name\":\"mien\",\"samplers\":[{\"input\":" + std::to_string(times) +
                  ",\"output\":" + std::to_string(weights) + ",\"interpolation\":\"LINEAR\"}],\"channels\":[";
  for (std::size_t n = 0; n < nodes; ++n) {
    if (n) j += ',';
    j += "{\"sampler\":0,\"target\":{\"node\":" + std::to_string(n) + ",\"path\":\"weights\"}}";
  }
  return j + "]}],";
}

std::string glb(std::string json, Bytes& bin) {
  // 12-byte header, JSON chunk (padded with spaces), BIN chunk (padded with zeros).
  while (json.size() % 4 != 0) json.push_back(' ');
  bin.pad4('\0');
  Bytes out;
  out.u32(0x46546C67u);  // "glTF"
  out.u32(2);
  out.u32(static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.data.size()));
  out.u32(static_cast<std::uint32_t>(json.size()));
  out.u32(0x4E4F534Au);  // "JSON"
  out.data += json;
  out.u32(static_cast<std::uint32_t>(bin.data.size()));
  out.u32(0x004E4942u);  // "BIN"
  out.data += bin.data;
  return out.data;
}

}  // namespace

std::string gltf(std::span<const Frame> frames, int tick_hz, const MorphMesh& mesh, bool binary) {
  return gltf(frames, tick_hz, std::span<const MorphMesh>(&mesh, 1), binary);
}

std::string gltf(std::span<const Frame> frames, int tick_hz, std::span<const MorphMesh> meshes, bool binary) {
  Layout layout;
  std::string nodes, mesh_list, scene;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const std::string sep = i ? "," : "";
    nodes += sep + "{\"name\":\"" + meshes[i].name + "\",\"mesh\":" + std::to_string(i) + "}";
    scene += sep + std::to_string(i);
    mesh_list += sep + mesh_json(layout, meshes[i]);
  }
  std::string j = "{\"asset\":{\"version\":\"2.0\",\"generator\":\"mien export\"},\"scene\":0,\"scenes\":[{\"nodes\":[" +
                  scene + "]}],\"nodes\":[" + nodes + "],\"meshes\":[" + mesh_list + "],";
  // Not metallic (glTF's default material is fully metallic, which renders the face black).
  j += "\"materials\":[{\"name\":\"mien\",\"pbrMetallicRoughness\":{\"metallicFactor\":0,\"roughnessFactor\":0.6}}],";
  j += animation_json(layout, frames, tick_hz, meshes.size());
  j += "\"buffers\":[{\"byteLength\":" + std::to_string(layout.bin.data.size());
  if (!binary) j += ",\"uri\":\"data:application/octet-stream;base64," + base64(layout.bin.data) + "\"";
  j += "}],\"bufferViews\":[" + layout.views_json() + "],\"accessors\":[" + layout.accessors_json() + "]}";
  if (!binary) return j + "\n";
  return glb(std::move(j), layout.bin);
}

}  // namespace mien::exporter
