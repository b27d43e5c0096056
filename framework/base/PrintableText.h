#pragma once
// Text from a file, made fit for a message: control characters escaped (\x07), cut after
// `max` characters with "...", so that binary junk from a broken file cannot garble the
// terminal or flood it. Every message that reaches the terminal goes through
// printableMessage() (the program's error output and the scene's message echo), and text
// quoted from a file goes through printableText() where the message is composed.
#include <string>
#include <string_view>

namespace sutura {

// One line: every control character escaped, at most `max` characters of `text`.
std::string printableText(std::string_view text, std::size_t max = 60);
// A whole message (several lines allowed): control characters other than '\n' escaped,
// the total cut after `max` characters with a note of how much was left out.
std::string printableMessage(std::string_view text, std::size_t max = 4000);

}  // namespace sutura
