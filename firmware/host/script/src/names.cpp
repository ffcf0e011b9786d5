#include "mien/script/names.hpp"

#include <algorithm>
#include <sstream>

#include "mien/engine/params.hpp"
#include "mien/did_you_mean.hpp"

namespace mien::script {

const std::vector<ParamName>& param_names() {
  static const std::vector<ParamName> names = [] {
    std::vector<ParamName> v;
    for (std::size_t p = 0; p < kParamCount; ++p) v.push_back({kParamInfo[p].name, std::uint64_t{1} << p});
    for (std::size_t p = 0; p < kParamCount; ++p) {
      if (kParamInfo[p].side != Side::left) continue;
      std::string base = kParamInfo[p].name;
      base.resize(base.size() - 2);
      v.push_back({base, (std::uint64_t{1} << p) | (std::uint64_t{1} << (p + 1))});
    }
    return v;
  }();
  return names;
}

std::optional<std::uint64_t> lookup_param(std::string_view name) {
  for (const auto& n : param_names())
    if (n.name == name) return n.mask;
  return std::nullopt;
}

std::optional<Channel> channel_by_name(std::string_view name) {
  for (std::size_t c = 0; c < kChannelCount; ++c)
    if (name == kChannelNames[c]) return static_cast<Channel>(c);
  return std::nullopt;
}

std::string channel_list() {
  std::string s;
  for (std::size_t c = 0; c < kChannelCount; ++c) s += (c ? "|" : "") + std::string(kChannelNames[c]);
  return s;
}

std::string suggest(std::string_view name, const std::vector<std::string>& candidates) {
  return did_you_mean(name, candidates);
}

std::string format_number(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

}  // namespace mien::script
