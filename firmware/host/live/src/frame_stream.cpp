#include "mien/live/frame_stream.hpp"

#include <cmath>

#include "mien/exporter/arkit.hpp"

namespace mien::live {
namespace {

// A float prints in its shortest form: 0.1235, not 0.12350000000000001.
float rounded(double v) { return static_cast<float>(std::round(v * 1e4) / 1e4); }

}  // namespace

bool frame_due(Tick k, int rate, int tick_hz) {
  if (rate <= 0) return false;
  if (rate >= tick_hz || k <= 0) return true;
  return (static_cast<std::int64_t>(k) * rate) / tick_hz != (static_cast<std::int64_t>(k - 1) * rate) / tick_hz;
}

Json frame_event(const Frame& frame, int tick_hz, bool arkit, const Json& id) {
  Json e = make_event("frame", id);
  e["tick"] = frame.tick;
  e["time"] = static_cast<double>(frame.tick) / tick_hz;
  if (!arkit) {
    Json values = Json::object();
    for (std::size_t p = 0; p < kParamCount; ++p) values[kParamInfo[p].name] = rounded(frame.value[p] / 16384.0);
    e["values"] = std::move(values);
    return e;
  }
  const exporter::ArkitFrame a = exporter::to_arkit(frame, tick_hz);
  Json weights = Json::object();
  for (std::size_t i = 0; i < exporter::kBlendshapeCount; ++i)
    weights[std::string(exporter::arkit_name(i))] = rounded(a.weight[i]);
  e["weights"] = std::move(weights);
  e["head"] = {rounded(a.head[0]), rounded(a.head[1]), rounded(a.head[2])};
  e["eyes"] = {rounded(a.left_eye[0]), rounded(a.left_eye[1])};
  return e;
}

}  // namespace mien::live
