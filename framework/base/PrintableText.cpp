#include "framework/base/PrintableText.h"

#include <cstdio>

namespace sutura {

namespace {

void appendEscaped(std::string& out, char c, bool keepNewline) {
  const unsigned char u = static_cast<unsigned char>(c);
  if ((u < 0x20 && !(keepNewline && c == '\n')) || u == 0x7f) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "\\x%02x", u);
    out += buf;
  } else {
    out += c;
  }
}

}  // namespace

std::string printableText(std::string_view text, std::size_t max) {
  std::string out;
  std::size_t shown = 0;
  for (char c : text) {
    if (++shown > max) {
      out += "...";
      break;
    }
    appendEscaped(out, c, false);
  }
  return out;
}

std::string printableMessage(std::string_view text, std::size_t max) {
  std::string out;
  const std::size_t kept = text.size() > max ? max : text.size();
  out.reserve(kept + 64);
  for (std::size_t i = 0; i < kept; ++i) appendEscaped(out, text[i], true);
  if (kept < text.size()) out += "... [" + std::to_string(text.size() - kept) + " more characters not shown]";
  return out;
}

}  // namespace sutura
