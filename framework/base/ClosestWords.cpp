#include "framework/base/ClosestWords.h"

#include <algorithm>
#include <cctype>

namespace sutura {

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t up = row[j];
      bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                  std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::vector<std::string> closestWords(std::string_view word, const std::vector<std::string>& candidates,
                                      std::size_t max) {
  // Close means: at most a third of the longer word changed (at least 2 edits allowed), or
  // one word contains the other ("Hookean" for "NeoHookean").
  auto lower = [](std::string_view s) {
    std::string l(s);
    for (char& c : l) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return l;
  };
  std::string w = lower(word.substr(0, 200));
  std::vector<std::pair<std::size_t, std::string>> scored;
  for (const auto& c : candidates) {
    std::size_t d = editDistance(w, c);
    std::size_t limit = std::max<std::size_t>(2, std::max(w.size(), c.size()) / 3);
    std::string lc = lower(c);
    bool contains = w.size() >= 3 && (lc.find(w) != std::string::npos || w.find(lc) != std::string::npos);
    if (d <= limit || contains) scored.emplace_back(d, c);
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> out;
  for (const auto& [d, c] : scored) {
    if (out.size() >= max) break;
    if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
  }
  return out;
}

std::string didYouMean(std::string_view word, const std::vector<std::string>& candidates) {
  std::vector<std::string> close = closestWords(word, candidates);
  if (close.empty()) return {};
  std::string s;
  for (const auto& c : close) {
    if (!s.empty()) s += ", ";
    s += c;
  }
  return " (did you mean " + s + "?)";
}

}  // namespace sutura
