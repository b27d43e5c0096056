#include "framework/core/Data.h"

#include "framework/base/PrintableText.h"

#include <cxxabi.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>

#include "framework/core/Component.h"

namespace sutura {

namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && isSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && isSpace(s.back())) s.remove_suffix(1);
  return s;
}

std::string quoted(std::string_view s) { return "'" + printableText(s) + "'"; }

// Splits a list: elements separated by white space and/or one comma. "1,,2", ",1" and
// "1," are errors (a missing element).
std::optional<std::string> splitList(std::string_view text, std::vector<std::string_view>& items) {
  items.clear();
  std::string_view s = trim(text);
  if (s.empty()) return std::nullopt;
  std::size_t i = 0;
  bool needItem = true;  // after start or a comma
  while (i < s.size()) {
    if (isSpace(s[i])) {
      ++i;
      continue;
    }
    if (s[i] == ',') {
      if (needItem) return "missing element before ',' in " + quoted(text);
      needItem = true;
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < s.size() && !isSpace(s[j]) && s[j] != ',') ++j;
    items.push_back(s.substr(i, j - i));
    needItem = false;
    i = j;
  }
  if (needItem) return "missing element after ',' in " + quoted(text);
  return std::nullopt;
}

std::optional<std::string> parseDouble(std::string_view word, double& out, bool allowNonFinite) {
  std::string_view s = word;
  if (s.empty()) return "empty value; a number is expected";
  if (s.front() == '+') s.remove_prefix(1);
  if (s.empty() || s.front() == '+') return quoted(word) + " is not a number";
  double v = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) return "number out of range: " + quoted(word);
  if (ec != std::errc() || ptr != s.data() + s.size()) return quoted(word) + " is not a number";
  if (!std::isfinite(v) && !allowNonFinite) return "expected a finite number, got " + quoted(word);
  out = v;
  return std::nullopt;
}

std::optional<std::string> parseInt(std::string_view word, int& out) {
  std::string_view s = word;
  if (s.empty()) return "empty value; an integer is expected";
  if (s.front() == '+') s.remove_prefix(1);
  if (s.empty() || s.front() == '+') return quoted(word) + " is not an integer";
  int v = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range) return "integer out of range: " + quoted(word);
  if (ec != std::errc() || ptr != s.data() + s.size()) return quoted(word) + " is not an integer";
  out = v;
  return std::nullopt;
}

std::string printDouble(double v) {
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, ptr) : std::string("?");
}

std::string formatBound(double v) { return printDouble(v); }

template <class Range>
std::string checkNumbers(const Range& values, const Constraint& c) {
  std::size_t n = 0;
  for (const auto& v : values) {
    std::string why = c.checkNumber(static_cast<double>(v));
    if (!why.empty()) return values.size() > 1 ? "element " + std::to_string(n) + ": " + why : why;
    ++n;
  }
  return {};
}

}  // namespace

// ---- FilePath ----

std::string FilePath::resolved() const {
  if (text_.empty()) return {};
  namespace fs = std::filesystem;
  fs::path p(text_);
  if (p.is_relative()) {
    std::error_code ec;
    fs::path base = baseDir_.empty() ? fs::current_path(ec) : fs::path(baseDir_);
    p = base / p;
  }
  return p.lexically_normal().string();
}

// ---- Constraint ----

std::string Constraint::describe() const {
  std::vector<std::string> parts;
  if (min && max) {
    parts.push_back(std::string("in ") + (minExclusive ? "(" : "[") + formatBound(*min) + ", " +
                    formatBound(*max) + (maxExclusive ? ")" : "]"));
  } else if (min) {
    parts.push_back(std::string(minExclusive ? "> " : ">= ") + formatBound(*min));
  } else if (max) {
    parts.push_back(std::string(maxExclusive ? "< " : "<= ") + formatBound(*max));
  }
  if (length) parts.push_back(std::to_string(*length) + " elements");
  if (minLength)
    parts.push_back("at least " + std::to_string(*minLength) + (*minLength == 1 ? " element" : " elements"));
  std::string s;
  for (const auto& p : parts) {
    if (!s.empty()) s += ", ";
    s += p;
  }
  return s;
}

std::string Constraint::checkNumber(double v) const {
  if (std::isnan(v)) return allowNonFinite ? std::string() : "value is not a number";
  bool bad = false;
  if (min && (minExclusive ? !(v > *min) : !(v >= *min))) bad = true;
  if (max && (maxExclusive ? !(v < *max) : !(v <= *max))) bad = true;
  if (!bad) return {};
  std::string range;
  if (min && max)
    range = std::string("in ") + (minExclusive ? "(" : "[") + formatBound(*min) + ", " + formatBound(*max) +
            (maxExclusive ? ")" : "]");
  else if (min)
    range = std::string(minExclusive ? "> " : ">= ") + formatBound(*min);
  else
    range = std::string(maxExclusive ? "< " : "<= ") + formatBound(*max);
  return "value " + printDouble(v) + " out of range: must be " + range;
}

std::string Constraint::checkLength(std::size_t n) const {
  if (length && n != *length)
    return "expected " + std::to_string(*length) + " elements, got " + std::to_string(n);
  if (minLength && n < *minLength)
    return "expected at least " + std::to_string(*minLength) + (*minLength == 1 ? " element" : " elements") +
           ", got " + std::to_string(n);
  return {};
}

Constraint Positive() {
  Constraint c;
  c.min = 0;
  c.minExclusive = true;
  return c;
}
Constraint NonNegative() {
  Constraint c;
  c.min = 0;
  return c;
}
Constraint InRange(double lo, double hi) {
  Constraint c;
  c.min = lo;
  c.max = hi;
  return c;
}
Constraint AtLeast(double lo) {
  Constraint c;
  c.min = lo;
  return c;
}
Constraint AtMost(double hi) {
  Constraint c;
  c.max = hi;
  return c;
}
Constraint Length(std::size_t n) {
  Constraint c;
  c.length = n;
  return c;
}
Constraint NonEmpty() {
  Constraint c;
  c.minLength = 1;
  return c;
}
Constraint AllowNonFinite() {
  Constraint c;
  c.allowNonFinite = true;
  return c;
}
Constraint operator&(Constraint a, const Constraint& b) {
  if (b.min && (!a.min || *b.min > *a.min || (*b.min == *a.min && b.minExclusive))) {
    a.min = b.min;
    a.minExclusive = b.minExclusive;
  }
  if (b.max && (!a.max || *b.max < *a.max || (*b.max == *a.max && b.maxExclusive))) {
    a.max = b.max;
    a.maxExclusive = b.maxExclusive;
  }
  if (b.length) a.length = b.length;
  if (b.minLength) a.minLength = std::max(a.minLength.value_or(0), *b.minLength);
  a.allowNonFinite = a.allowNonFinite || b.allowNonFinite;
  return a;
}

// ---- traits ----

std::optional<std::string> DataTraits<double>::parse(std::string_view text, double& out,
                                                     const ParseContext&) {
  // Numbers of a scene are finite unless the field says otherwise; the check is redone by
  // Constraint, so parse accepts inf/nan words here and lets check() decide.
  std::string_view s = trim(text);
  if (s.find_first_of(" \t\n\r,") != std::string_view::npos)
    return "expected one number, got " + quoted(text);
  return parseDouble(s, out, true);
}
std::string DataTraits<double>::print(const double& v) { return printDouble(v); }
std::string DataTraits<double>::check(const double& v, const Constraint& c) {
  if (!std::isfinite(v) && !c.allowNonFinite) return "expected a finite number, got " + printDouble(v);
  return c.checkNumber(v);
}

std::optional<std::string> DataTraits<int>::parse(std::string_view text, int& out, const ParseContext&) {
  std::string_view s = trim(text);
  if (s.find_first_of(" \t\n\r,") != std::string_view::npos)
    return "expected one integer, got " + quoted(text);
  return parseInt(s, out);
}
std::string DataTraits<int>::print(const int& v) { return std::to_string(v); }
std::string DataTraits<int>::check(const int& v, const Constraint& c) { return c.checkNumber(v); }

std::optional<std::string> DataTraits<bool>::parse(std::string_view text, bool& out, const ParseContext&) {
  std::string_view s = trim(text);
  if (s == "true" || s == "1")
    out = true;
  else if (s == "false" || s == "0")
    out = false;
  else
    return quoted(text) + " is not a boolean (true, false, 1 or 0)";
  return std::nullopt;
}

std::optional<std::string> DataTraits<std::string>::parse(std::string_view text, std::string& out,
                                                          const ParseContext&) {
  out = std::string(text);
  return std::nullopt;
}
std::string DataTraits<std::string>::check(const std::string& v, const Constraint& c) {
  if (c.minLength && v.size() < *c.minLength) return "must not be empty";
  return {};
}

std::optional<std::string> DataTraits<Vec3>::parse(std::string_view text, Vec3& out, const ParseContext&) {
  std::vector<std::string_view> items;
  if (auto e = splitList(text, items)) return e;
  if (items.size() != 3)
    return "expected 3 numbers, got " + std::to_string(items.size()) + " in " + quoted(text);
  Vec3 v;
  for (int k = 0; k < 3; ++k)
    if (auto e = parseDouble(items[k], v[k], true)) return e;
  out = v;
  return std::nullopt;
}
std::string DataTraits<Vec3>::print(const Vec3& v) {
  return printDouble(v[0]) + " " + printDouble(v[1]) + " " + printDouble(v[2]);
}
std::string DataTraits<Vec3>::check(const Vec3& v, const Constraint& c) {
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(v[k]) && !c.allowNonFinite)
      return "element " + std::to_string(k) + ": expected a finite number";
  std::vector<double> values(v.data(), v.data() + 3);
  return checkNumbers(values, c);
}

std::optional<std::string> DataTraits<std::vector<double>>::parse(std::string_view text,
                                                                  std::vector<double>& out,
                                                                  const ParseContext&) {
  std::vector<std::string_view> items;
  if (auto e = splitList(text, items)) return e;
  std::vector<double> values(items.size());
  for (std::size_t i = 0; i < items.size(); ++i)
    if (auto e = parseDouble(items[i], values[i], true)) return "element " + std::to_string(i) + ": " + *e;
  out = std::move(values);
  return std::nullopt;
}
std::string DataTraits<std::vector<double>>::print(const std::vector<double>& v) {
  std::string s;
  for (double x : v) {
    if (!s.empty()) s += " ";
    s += printDouble(x);
  }
  return s;
}
std::string DataTraits<std::vector<double>>::check(const std::vector<double>& v, const Constraint& c) {
  if (auto why = c.checkLength(v.size()); !why.empty()) return why;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]) && !c.allowNonFinite)
      return "element " + std::to_string(i) + ": expected a finite number";
  return checkNumbers(v, c);
}

std::optional<std::string> DataTraits<std::vector<int>>::parse(std::string_view text, std::vector<int>& out,
                                                               const ParseContext&) {
  std::vector<std::string_view> items;
  if (auto e = splitList(text, items)) return e;
  std::vector<int> values(items.size());
  for (std::size_t i = 0; i < items.size(); ++i)
    if (auto e = parseInt(items[i], values[i])) return "element " + std::to_string(i) + ": " + *e;
  out = std::move(values);
  return std::nullopt;
}
std::string DataTraits<std::vector<int>>::print(const std::vector<int>& v) {
  std::string s;
  for (int x : v) {
    if (!s.empty()) s += " ";
    s += std::to_string(x);
  }
  return s;
}
std::string DataTraits<std::vector<int>>::check(const std::vector<int>& v, const Constraint& c) {
  if (auto why = c.checkLength(v.size()); !why.empty()) return why;
  return checkNumbers(v, c);
}

std::optional<std::string> DataTraits<std::vector<std::string>>::parse(std::string_view text,
                                                                       std::vector<std::string>& out,
                                                                       const ParseContext&) {
  std::vector<std::string_view> items;
  if (auto e = splitList(text, items)) return e;
  out.assign(items.begin(), items.end());
  return std::nullopt;
}
std::string DataTraits<std::vector<std::string>>::print(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) {
    if (!s.empty()) s += " ";
    s += x;
  }
  return s;
}
std::string DataTraits<std::vector<std::string>>::check(const std::vector<std::string>& v,
                                                        const Constraint& c) {
  return c.checkLength(v.size());
}

std::optional<std::string> parseWord(std::string_view text, const std::vector<std::string>& words,
                                     std::size_t& index) {
  std::string_view word = trim(text);
  for (std::size_t i = 0; i < words.size(); ++i)
    if (words[i] == word) {
      index = i;
      return std::nullopt;
    }
  std::string allowed;
  for (const auto& w : words) allowed += (allowed.empty() ? "" : "|") + w;
  return quoted(word) + " is not one of " + allowed + didYouMean(word, words);
}

std::optional<std::string> DataTraits<FilePath>::parse(std::string_view text, FilePath& out,
                                                       const ParseContext& context) {
  std::string_view s = trim(text);
  if (s.find('\0') != std::string_view::npos) return "a file path cannot contain a NUL character";
  out = FilePath(std::string(s), context.baseDir);
  return std::nullopt;
}
std::string DataTraits<FilePath>::check(const FilePath& v, const Constraint& c) {
  if (c.minLength && v.empty()) return "must not be empty";
  return {};
}

// ---- BaseData ----

BaseData::BaseData(Component* owner, std::string name, std::string help, std::string unit, bool required,
                   Constraint constraint)
    : owner_(owner),
      name_(std::move(name)),
      help_(std::move(help)),
      unit_(std::move(unit)),
      required_(required),
      constraint_(std::move(constraint)) {
  if (owner_) owner_->addField(this);
}

void BaseData::read(const std::string& text, const SourceLocation& where, const ParseContext& context) {
  givenAt_ = where;
  std::string owner = owner_ ? owner_->label() : std::string();
  if (!isComponentLink() && !text.empty() && text[0] == '@' && !(text.size() > 1 && text[1] == '@')) {
    std::string path = text.substr(1);
    std::string_view t = trim(path);
    if (t.empty()) throw InputError("a link '@' needs a path, e.g. @component.field", where, owner, name_);
    fieldLinkPath_ = std::string(t);
    set_ = true;
    return;
  }
  std::string_view value = text;
  if (!isComponentLink() && text.size() > 1 && text[0] == '@' && text[1] == '@') value.remove_prefix(1);
  if (auto error = parseValue(value, context)) throw InputError(*error, where, owner, name_);
  fieldLinkPath_.clear();
  std::string why = checkValue();
  if (!why.empty()) throw InputError(why, where, owner, name_);
  set_ = true;
}

std::string readableTypeName(const std::type_info& type) {
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> demangled(
      abi::__cxa_demangle(type.name(), nullptr, nullptr, &status), std::free);
  std::string name = (status == 0 && demangled) ? demangled.get() : type.name();
  for (std::size_t p; (p = name.find("sutura::")) != std::string::npos;) name.erase(p, 8);
  return name;
}

}  // namespace sutura
