#include "mien/hal/fake_gpio_lines.hpp"

#include <algorithm>

namespace mien::hal {

GpioError FakeGpioLines::request_outputs(const char* /*chip*/, const char* const* names, std::size_t count,
                                         const char* /*consumer*/, std::size_t& failed_index) {
  requested_.clear();
  for (std::size_t i = 0; i < count; ++i) {
    const char* alias = gpio_line_alias(names[i]);
    const auto exists = [&](const char* n) {
      return n != nullptr && std::find(existing_.begin(), existing_.end(), n) != existing_.end();
    };
    if (!exists(names[i]) && !exists(alias)) {
      failed_index = i;
      requested_.clear();
      return GpioError::line_not_found;
    }
    requested_.emplace_back(names[i]);
  }
  levels_.assign(count, false);
  released_ = false;
  return GpioError::none;
}

bool FakeGpioLines::set(std::size_t line, bool high) {
  if (line >= requested_.size()) return false;
  ++writes_;
  levels_[line] = high;
  if (keep_log_) log_.push_back({line, high});
  if (listener_) listener_(line, high);
  return true;
}

}  // namespace mien::hal
