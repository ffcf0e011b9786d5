#include "mien/exporter/arkit.hpp"

#include <algorithm>

#include "mien/exporter/mapping.hpp"

namespace mien::exporter {

std::string_view arkit_name(std::size_t i) noexcept { return i < kBlendshapeCount ? kArkitMapping[i].arkit : ""; }
std::string_view livelink_name(std::size_t i) noexcept {
  return i < kBlendshapeCount ? kArkitMapping[i].livelink : "";
}
std::size_t arkit_index(std::string_view camel_case) noexcept {
  for (std::size_t i = 0; i < kBlendshapeCount; ++i)
    if (kArkitMapping[i].arkit == camel_case) return i;
  return kBlendshapeCount;
}

ArkitFrame to_arkit(const Frame& frame, int tick_hz) noexcept {
  ArkitFrame out;
  out.time_s = tick_hz > 0 ? static_cast<double>(frame.tick) / tick_hz : 0.0;
  for (std::size_t i = 0; i < kBlendshapeCount; ++i) {
    const BlendshapeMapping& m = kArkitMapping[i];
    double v = 0;
    if (m.combine == Combine::sum) {
      for (std::size_t k = 0; k < m.term_count; ++k) v += m.terms[k].weight * param_value(frame, m.terms[k].param);
    } else if (m.combine == Combine::min) {
      v = 1;
      for (std::size_t k = 0; k < m.term_count; ++k)
        v = std::min(v, m.terms[k].weight * param_value(frame, m.terms[k].param));
    }
    out.weight[i] = static_cast<float>(std::clamp(v, 0.0, 1.0));
  }
  out.head = {static_cast<float>(param_value(frame, Param::head_yaw) * kHeadYawFullScaleRad),
              static_cast<float>(param_value(frame, Param::head_pitch) * kHeadPitchFullScaleRad),
              static_cast<float>(param_value(frame, Param::head_roll) * kHeadRollFullScaleRad)};
  out.left_eye = {static_cast<float>(param_value(frame, Param::eye_yaw) * kEyeYawFullScaleRad),
                  static_cast<float>(param_value(frame, Param::eye_pitch) * kEyePitchFullScaleRad), 0.0f};
  out.right_eye = out.left_eye;
  return out;
}

}  // namespace mien::exporter
