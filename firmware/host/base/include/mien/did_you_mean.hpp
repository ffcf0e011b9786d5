// " (did you mean 'x'?)" for a misspelt name: the closest candidate by edit
// distance (Levenshtein), if it is close — within 3 edits, or a third of the
// name's length for long names. One copy for every reader that suggests
// (markup tags and attributes, board files). Hosted.
#pragma once
#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

namespace mien {

// Case-insensitive (ASCII): <movement> is one edit from nothing but
// <MOVEMENT>.
inline std::size_t edit_distance(std::string_view a, std::string_view b) {
  const auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; };
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (lower(a[i - 1]) == lower(b[j - 1]) ? 0u : 1u)});
      diag = up;
    }
  }
  return row[b.size()];
}

inline std::string did_you_mean(std::string_view name, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(3, name.size() / 3) + 1;
  for (const auto& c : candidates) {
    // The distance is at least the difference in length: a 10 MB name is
    // not compared character by character with every candidate.
    const std::size_t length_difference = name.size() > c.size() ? name.size() - c.size() : c.size() - name.size();
    if (length_difference >= best_distance) continue;
    const std::size_t d = edit_distance(name, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

}  // namespace mien
