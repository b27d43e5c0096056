#pragma once
// Text from a scene file, made fit for a one-line message: control characters escaped
// (\x07), cut after `max` characters with "...", so that binary junk from a broken file
// cannot garble the terminal or flood it.
#include <string>
#include <string_view>

namespace sutura {

std::string printableText(std::string_view text, std::size_t max = 60);

}  // namespace sutura
