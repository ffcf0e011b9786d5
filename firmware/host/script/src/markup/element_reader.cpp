#include "element_reader.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>

namespace mien::script {
namespace {

// What a newcomer writes for a number and what to write instead: a unit
// ("0.5s", "500ms"), a percentage, a decimal comma.
std::string number_hint(std::string_view v) {
  const auto plain = [](std::string_view digits, double scale) {
    double x = 0;
    const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), x);
    if (digits.empty() || ec != std::errc() || ptr != digits.data() + digits.size() || !std::isfinite(x))
      return std::string();
    return format_number(x * scale);
  };
  const auto ends_with = [&](std::string_view suffix) {
    return v.size() > suffix.size() && v.substr(v.size() - suffix.size()) == suffix;
  };
  const auto without = [&](std::size_t n) { return trim(v.substr(0, v.size() - n)); };
  std::string meant;
  std::string why;
  if (ends_with("ms")) {
    meant = plain(without(2), 0.001);
    why = "times are in seconds, without a unit";
  } else if (ends_with("s")) {
    meant = plain(without(1), 1);
    why = "times are in seconds, without a unit";
  } else if (ends_with("%")) {
    meant = plain(without(1), 0.01);
    why = "levels are fractions, without a %";
  } else if (v.find(',') != std::string_view::npos && v.find(',') == v.rfind(',')) {
    std::string dotted(v);
    dotted[dotted.find(',')] = '.';
    meant = plain(dotted, 1);
    why = "the decimal separator is a point";
  }
  return meant.empty() ? std::string() : "; " + why + ": did you mean '" + meant + "'?";
}

}  // namespace

std::optional<double> ElementReader::number(const pugi::xml_attribute& a, const std::string& what) const {
  const std::string_view v = trim(a.value());
  double out = 0;
  const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
  if (v.empty() || ec != std::errc() || ptr != v.data() + v.size() || !std::isfinite(out)) {
    error(a, what + " '" + a.name() + "' must be a finite number, not '" + a.value() + "'" + number_hint(v));
    return std::nullopt;
  }
  return out;
}

std::optional<Nanoseconds> ElementReader::seconds(const pugi::xml_attribute& a, const std::string& what) const {
  const auto ns = parse_seconds(a.value());
  if (!ns) {
    if (number(a, what))
      error(a, std::string("'") + a.name() + "' is too large: times are at most " +
                   std::to_string(kMaxNanoseconds / kNsPerSecond) + " s");
    return std::nullopt;
  }
  return ns;
}

std::optional<bool> ElementReader::on_off(const pugi::xml_attribute& a) const {
  const std::string_view v = trim(a.value());
  if (v == "on") return true;
  if (v == "off") return false;
  error(a, std::string("'") + a.name() + "' must be on or off, not '" + a.value() + "'");
  return std::nullopt;
}

std::optional<double> ElementReader::number_in(const pugi::xml_attribute& a, const std::string& what, double lo,
                                               double hi, const std::string& range_text) const {
  const auto v = number(a, what);
  if (!v) return std::nullopt;
  if (*v < lo || *v > hi) {
    error(a, std::string(a.name()) + "=\"" + a.value() + "\" is out of range: " + range_text);
    return std::nullopt;
  }
  return v;
}

}  // namespace mien::script
