#include "framework/core/Link.h"

#include "framework/core/Component.h"

namespace sutura {

std::optional<std::string> BaseLink::parseValue(std::string_view text, const ParseContext&) {
  std::size_t b = text.find_first_not_of(" \t\r\n");
  std::size_t e = text.find_last_not_of(" \t\r\n");
  std::string_view s = b == std::string_view::npos ? std::string_view() : text.substr(b, e - b + 1);
  if (s.empty() || s.front() != '@')
    return "a link starts with '@' (e.g. @name or @/node/name), got '" + std::string(s) + "'";
  s.remove_prefix(1);
  if (s.empty()) return "a link '@' needs a path, e.g. @name";
  path_ = std::string(s);
  return std::nullopt;
}

std::string describeComponent(const Component* component) {
  return component->path() + " (" + component->className() + ")";
}

}  // namespace sutura
