// Names a script uses: parameters (canonical, or a base name for both
// sides), channels, and "did you mean" suggestions among candidates.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mien/engine/channel.hpp"
#include "mien/text.hpp"

namespace mien::script {

// Parameter names: the 40 canonical ones, then the base names (without
// _l/_r) that set both sides; mask has a bit per parameter named.
struct ParamName {
  std::string name;
  std::uint64_t mask;
};
const std::vector<ParamName>& param_names();
std::optional<std::uint64_t> lookup_param(std::string_view name);

std::optional<Channel> channel_by_name(std::string_view name);
std::string channel_list();  // "manipulator|speech|..."

// " (did you mean 'X'?)" for the closest candidate within 3 edits (the
// first of equally close ones), or "".
std::string suggest(std::string_view name, const std::vector<std::string>& candidates);


// A number as messages print it (iostream's default: 0.3, 1e+06).
std::string format_number(double v);

}  // namespace mien::script
