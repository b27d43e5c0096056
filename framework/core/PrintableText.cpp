#include "framework/core/PrintableText.h"

#include <cstdio>

namespace sutura {

std::string printableText(std::string_view text, std::size_t max) {
  std::string out;
  std::size_t shown = 0;
  for (char c : text) {
    if (++shown > max) {
      out += "...";
      break;
    }
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace sutura
