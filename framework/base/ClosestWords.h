#pragma once
// "Did you mean" for names a user typed: component types, fields, enumeration words,
// regions. In base so that every layer can suggest the closest name in its messages.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace sutura {

// Edit distance (Levenshtein, case-insensitive) and the closest candidates to a word.
std::size_t editDistance(std::string_view a, std::string_view b);
std::vector<std::string> closestWords(std::string_view word, const std::vector<std::string>& candidates,
                                      std::size_t max = 3);
// " (did you mean a, b?)" or "" when nothing is close.
std::string didYouMean(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace sutura
