#pragma once
// Reads a text mesh file line by line or token by token, keeping the line number so that
// every error names file:line. Numbers are parsed strictly: the whole token must be a
// number ("1.5x", "nan" and "inf" are errors).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "framework/base/Error.h"

namespace sutura::mesh {

struct Token {
  std::string_view text;
  int line = 0;
};

struct Line {
  int number = 0;
  std::string_view text;
  std::vector<std::string_view> tokens;
};

class TextScanner {
 public:
  TextScanner(std::string text, std::string file);
  // Text that starts at line `firstLine` of `file` (e.g. the contents of an XML element).
  TextScanner(std::string text, std::string file, int firstLine);
  // Throws MeshError when the file is missing, not a regular file, larger than
  // inputFileLimit() (InputFile.h) or unreadable.
  static TextScanner fromFile(const std::string& path);
  // The whole file, with the same checks and errors as fromFile().
  static std::string readText(const std::string& path);

  const std::string& file() const { return file_; }
  // Next line that is not blank; false at end of file.
  bool nextLine(Line& out);
  // Next whitespace-separated token, across lines; nothing at end of file.
  std::optional<Token> nextToken();
  // The token nextToken() would return, without consuming it.
  std::optional<Token> peekToken();
  // Like nextToken() but end of file is an error saying what was expected.
  Token expectToken(const std::string& what);
  bool atEnd();  // only whitespace left

  SourceLocation at(int line) const { return {file_, line}; }
  int line() const { return line_; }  // line of the cursor
  [[noreturn]] void fail(int line, const std::string& message) const { throw MeshError(message, at(line)); }

  long long toInt(const Token& token, const std::string& what) const;
  // An integer in [min, max]: what a file says is range-checked before it is narrowed.
  long long toIntIn(const Token& token, const std::string& what, long long min, long long max) const;
  double toDouble(const Token& token, const std::string& what) const;
  // Token-stream shortcuts.
  long long expectInt(const std::string& what) { return toInt(expectToken(what), what); }
  double expectDouble(const std::string& what) { return toDouble(expectToken(what), what); }

 private:
  std::string text_;
  std::string file_;
  size_t pos_ = 0;
  int line_ = 1;
};

}  // namespace sutura::mesh
