#include "framework/mechanics/mesh/TextScanner.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "framework/base/InputFile.h"
#include "framework/base/PrintableText.h"

namespace sutura::mesh {
namespace {
bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

std::string shown(std::string_view token) { return "'" + printableText(token, 40) + "'"; }
}  // namespace

TextScanner::TextScanner(std::string text, std::string file)
    : text_(std::move(text)), file_(std::move(file)) {}

TextScanner::TextScanner(std::string text, std::string file, int firstLine)
    : text_(std::move(text)), file_(std::move(file)), line_(firstLine > 0 ? firstLine : 1) {}

TextScanner TextScanner::fromFile(const std::string& path) { return TextScanner(readText(path), path); }

std::string TextScanner::readText(const std::string& path) {
  return readInputFile<MeshError>(path, "mesh file");
}

bool TextScanner::nextLine(Line& out) {
  while (pos_ < text_.size()) {
    const size_t end = text_.find('\n', pos_);
    const size_t stop = end == std::string::npos ? text_.size() : end;
    out.number = line_;
    out.text = std::string_view(text_).substr(pos_, stop - pos_);
    pos_ = end == std::string::npos ? text_.size() : end + 1;
    ++line_;
    out.tokens.clear();
    size_t i = 0;
    while (i < out.text.size()) {
      while (i < out.text.size() && isSpace(out.text[i])) ++i;
      size_t j = i;
      while (j < out.text.size() && !isSpace(out.text[j])) ++j;
      if (j > i) out.tokens.push_back(out.text.substr(i, j - i));
      i = j;
    }
    if (!out.tokens.empty()) {
      while (!out.text.empty() && out.text.back() == '\r') out.text.remove_suffix(1);
      return true;
    }
  }
  return false;
}

std::optional<Token> TextScanner::nextToken() {
  while (pos_ < text_.size() && isSpace(text_[pos_])) {
    if (text_[pos_] == '\n') ++line_;
    ++pos_;
  }
  if (pos_ >= text_.size()) return std::nullopt;
  const size_t start = pos_;
  while (pos_ < text_.size() && !isSpace(text_[pos_])) ++pos_;
  return Token{std::string_view(text_).substr(start, pos_ - start), line_};
}

Token TextScanner::expectToken(const std::string& what) {
  auto t = nextToken();
  if (!t) fail(line_, "file ends early (truncated?): expected " + what);
  return *t;
}

std::optional<Token> TextScanner::peekToken() {
  const size_t savedPos = pos_;
  const int savedLine = line_;
  auto t = nextToken();
  pos_ = savedPos;
  line_ = savedLine;
  return t;
}

bool TextScanner::atEnd() {
  const size_t savedPos = pos_;
  const int savedLine = line_;
  const bool end = !nextToken();
  pos_ = savedPos;
  line_ = savedLine;
  return end;
}

long long TextScanner::toInt(const Token& token, const std::string& what) const {
  std::string_view s = token.text;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  long long value = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec == std::errc::result_out_of_range)
    fail(token.line, what + " " + shown(token.text) + " is out of range");
  if (ec != std::errc() || ptr != s.data() + s.size() || s.empty())
    fail(token.line, "expected an integer for " + what + ", found " + shown(token.text));
  return value;
}

long long TextScanner::toIntIn(const Token& token, const std::string& what, long long min,
                               long long max) const {
  const long long value = toInt(token, what);
  if (value < min || value > max)
    fail(token.line, what + " " + shown(token.text) + " is out of range [" + std::to_string(min) + ", " +
                         std::to_string(max) + "]");
  return value;
}

double TextScanner::toDouble(const Token& token, const std::string& what) const {
  std::string_view s = token.text;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double value = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || ptr != s.data() + s.size() || s.empty())
    fail(token.line, "expected a number for " + what + ", found " + shown(token.text));
  if (!std::isfinite(value)) fail(token.line, what + " is not finite: " + shown(token.text));
  return value;
}

}  // namespace sutura::mesh
