#include "framework/io/Json.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace sutura {

// ---- JsonObject ---------------------------------------------------------------

JsonObject& JsonObject::set(const std::string& key, JsonValue value) {
  for (auto& [k, v] : items_)
    if (k == key) {
      v = std::move(value);
      return *this;
    }
  items_.emplace_back(key, std::move(value));
  return *this;
}

bool JsonObject::contains(const std::string& key) const {
  for (const auto& item : items_)
    if (item.first == key) return true;
  return false;
}

const JsonValue& JsonObject::at(const std::string& key) const {
  for (const auto& item : items_)
    if (item.first == key) return item.second;
  throw std::out_of_range("JSON object has no key \"" + key + "\"");
}

JsonValue& JsonObject::at(const std::string& key) {
  return const_cast<JsonValue&>(static_cast<const JsonObject&>(*this).at(key));
}

JsonObject& JsonObject::child(const std::string& key) {
  if (!contains(key) || at(key).type() != JsonValue::Type::Object) set(key, JsonObject());
  return at(key).asObject();
}

// ---- JsonValue ----------------------------------------------------------------

JsonValue::JsonValue(JsonArray a) : type_(Type::Array), array_(std::make_unique<JsonArray>(std::move(a))) {}
JsonValue::JsonValue(JsonObject o)
    : type_(Type::Object), object_(std::make_unique<JsonObject>(std::move(o))) {}
JsonValue::~JsonValue() = default;

JsonValue::JsonValue(const JsonValue& other)
    : type_(other.type_),
      bool_(other.bool_),
      int_(other.int_),
      number_(other.number_),
      string_(other.string_) {
  if (other.array_) array_ = std::make_unique<JsonArray>(*other.array_);
  if (other.object_) object_ = std::make_unique<JsonObject>(*other.object_);
}

JsonValue& JsonValue::operator=(const JsonValue& other) {
  if (this != &other) {
    JsonValue copy(other);
    *this = std::move(copy);
  }
  return *this;
}

namespace {
const char* typeName(JsonValue::Type t) {
  switch (t) {
    case JsonValue::Type::Null:
      return "null";
    case JsonValue::Type::Bool:
      return "boolean";
    case JsonValue::Type::Integer:
      return "integer";
    case JsonValue::Type::Number:
      return "number";
    case JsonValue::Type::String:
      return "string";
    case JsonValue::Type::Array:
      return "array";
    case JsonValue::Type::Object:
      return "object";
  }
  return "?";
}
[[noreturn]] void wrongType(JsonValue::Type have, const char* want) {
  throw JsonError(std::string("JSON value is a ") + typeName(have) + ", not a " + want);
}
}  // namespace

bool JsonValue::asBool() const {
  if (type_ != Type::Bool) wrongType(type_, "boolean");
  return bool_;
}
long long JsonValue::asInteger() const {
  if (type_ != Type::Integer) wrongType(type_, "integer");
  return int_;
}
double JsonValue::asDouble() const {
  if (type_ == Type::Integer) return static_cast<double>(int_);
  if (type_ != Type::Number) wrongType(type_, "number");
  return number_;
}
const std::string& JsonValue::asString() const {
  if (type_ != Type::String) wrongType(type_, "string");
  return string_;
}
const JsonArray& JsonValue::asArray() const {
  if (type_ != Type::Array) wrongType(type_, "array");
  return *array_;
}
JsonArray& JsonValue::asArray() {
  if (type_ != Type::Array) wrongType(type_, "array");
  return *array_;
}
const JsonObject& JsonValue::asObject() const {
  if (type_ != Type::Object) wrongType(type_, "object");
  return *object_;
}
JsonObject& JsonValue::asObject() {
  if (type_ != Type::Object) wrongType(type_, "object");
  return *object_;
}

// ---- writer -------------------------------------------------------------------

std::string formatDouble(double d, const std::string& where) {
  if (!std::isfinite(d))
    throw JsonError("cannot write " + std::string(std::isnan(d) ? "NaN" : "an infinite number") + " as JSON" +
                    (where.empty() ? std::string() : " (at " + where + ")"));
  char buffer[64];
  auto result = std::to_chars(buffer, buffer + sizeof buffer, d);  // shortest round-trip form
  std::string s(buffer, result.ptr);
  // Keep the value a JSON number that reads back as a double, not an integer: "2" -> "2.0".
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

namespace {

void writeString(std::string& out, const std::string& s) {
  out += '"';
  for (unsigned char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      default:
        if (c < 0x20) {
          char esc[8];
          std::snprintf(esc, sizeof esc, "\\u%04x", c);
          out += esc;
        } else {
          out += static_cast<char>(c);  // UTF-8 passes through unchanged
        }
    }
  }
  out += '"';
}

void newline(std::string& out, int indent, int depth) {
  if (indent <= 0) return;
  out += '\n';
  out.append(static_cast<std::size_t>(indent * depth), ' ');
}

void write(std::string& out, const JsonValue& v, int indent, int depth, const std::string& path) {
  switch (v.type()) {
    case JsonValue::Type::Null:
      out += "null";
      break;
    case JsonValue::Type::Bool:
      out += v.asBool() ? "true" : "false";
      break;
    case JsonValue::Type::Integer:
      out += std::to_string(v.asInteger());
      break;
    case JsonValue::Type::Number:
      out += formatDouble(v.asDouble(), path.empty() ? "top level" : path);
      break;
    case JsonValue::Type::String:
      writeString(out, v.asString());
      break;
    case JsonValue::Type::Array: {
      const auto& a = v.asArray();
      if (a.empty()) {
        out += "[]";
        break;
      }
      // Arrays of plain numbers stay on one line: a position or a list of values reads better so.
      bool flat = true;
      for (const auto& e : a) flat = flat && (e.isNumeric() || e.type() == JsonValue::Type::Bool);
      out += '[';
      for (std::size_t i = 0; i < a.size(); ++i) {
        if (i) out += flat || indent <= 0 ? ", " : ",";
        if (!flat) newline(out, indent, depth + 1);
        write(out, a[i], indent, depth + 1, path + "[" + std::to_string(i) + "]");
      }
      if (!flat) newline(out, indent, depth);
      out += ']';
      break;
    }
    case JsonValue::Type::Object: {
      const auto& o = v.asObject();
      if (o.empty()) {
        out += "{}";
        break;
      }
      out += '{';
      bool first = true;
      for (const auto& [key, value] : o.items()) {
        if (!first) out += indent <= 0 ? ", " : ",";
        first = false;
        newline(out, indent, depth + 1);
        writeString(out, key);
        out += ": ";
        write(out, value, indent, depth + 1, path.empty() ? key : path + "." + key);
      }
      newline(out, indent, depth);
      out += '}';
      break;
    }
  }
}

}  // namespace

std::string toJson(const JsonValue& value, int indent) {
  std::string out;
  write(out, value, indent, 0, "");
  if (indent > 0) out += '\n';
  return out;
}

// ---- reader -------------------------------------------------------------------

namespace {

class Reader {
 public:
  explicit Reader(std::string_view text) : text_(text) {}

  JsonValue document() {
    skipSpace();
    JsonValue v = value(0);
    skipSpace();
    if (pos_ != text_.size()) fail("unexpected text after the JSON value");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    int line = 1, column = 1;
    for (std::size_t i = 0; i < pos_ && i < text_.size(); ++i) {
      if (text_[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    throw JsonError("JSON line " + std::to_string(line) + ", column " + std::to_string(column) + ": " + what);
  }

  void skipSpace() {
    while (pos_ < text_.size() &&
           (text_[pos_] == ' ' || text_[pos_] == '\n' || text_[pos_] == '\r' || text_[pos_] == '\t'))
      ++pos_;
  }

  bool consume(std::string_view word) {
    if (text_.substr(pos_, word.size()) != word) return false;
    pos_ += word.size();
    return true;
  }

  JsonValue value(int depth) {
    if (depth > 200) fail("nesting too deep");
    if (pos_ >= text_.size()) fail("unexpected end of text");
    char c = text_[pos_];
    if (c == '{') return object(depth);
    if (c == '[') return array(depth);
    if (c == '"') return JsonValue(string());
    if (consume("true")) return JsonValue(true);
    if (consume("false")) return JsonValue(false);
    if (consume("null")) return JsonValue();
    if (c == '-' || (c >= '0' && c <= '9')) return number();
    fail(std::string("unexpected character '") + c + "'");
  }

  JsonValue object(int depth) {
    ++pos_;  // {
    JsonObject o;
    skipSpace();
    if (consume("}")) return JsonValue(std::move(o));
    while (true) {
      skipSpace();
      if (pos_ >= text_.size() || text_[pos_] != '"') fail("expected a key in double quotes");
      std::string key = string();
      if (o.contains(key)) fail("duplicate key \"" + key + "\"");
      skipSpace();
      if (!consume(":")) fail("expected ':' after a key");
      skipSpace();
      o.set(key, value(depth + 1));
      skipSpace();
      if (consume(",")) continue;
      if (consume("}")) return JsonValue(std::move(o));
      fail("expected ',' or '}' in an object");
    }
  }

  JsonValue array(int depth) {
    ++pos_;  // [
    JsonArray a;
    skipSpace();
    if (consume("]")) return JsonValue(std::move(a));
    while (true) {
      skipSpace();
      a.push_back(value(depth + 1));
      skipSpace();
      if (consume(",")) continue;
      if (consume("]")) return JsonValue(std::move(a));
      fail("expected ',' or ']' in an array");
    }
  }

  static void appendUtf8(std::string& out, unsigned cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  unsigned hex4() {
    if (pos_ + 4 > text_.size()) fail("truncated \\u escape");
    unsigned v = 0;
    for (int i = 0; i < 4; ++i) {
      char h = text_[pos_++];
      v <<= 4;
      if (h >= '0' && h <= '9')
        v |= static_cast<unsigned>(h - '0');
      else if (h >= 'a' && h <= 'f')
        v |= static_cast<unsigned>(h - 'a' + 10);
      else if (h >= 'A' && h <= 'F')
        v |= static_cast<unsigned>(h - 'A' + 10);
      else
        fail("bad hexadecimal digit in a \\u escape");
    }
    return v;
  }

  std::string string() {
    ++pos_;  // opening quote
    std::string out;
    while (true) {
      if (pos_ >= text_.size()) fail("unterminated string");
      char c = text_[pos_++];
      if (c == '"') return out;
      if (static_cast<unsigned char>(c) < 0x20) fail("control character inside a string");
      if (c != '\\') {
        out += c;
        continue;
      }
      if (pos_ >= text_.size()) fail("unterminated escape");
      char e = text_[pos_++];
      switch (e) {
        case '"':
          out += '"';
          break;
        case '\\':
          out += '\\';
          break;
        case '/':
          out += '/';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          unsigned cp = hex4();
          if (cp >= 0xD800 && cp < 0xDC00) {  // surrogate pair
            if (!consume("\\u")) fail("lone high surrogate");
            unsigned low = hex4();
            if (low < 0xDC00 || low >= 0xE000) fail("bad low surrogate");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          } else if (cp >= 0xDC00 && cp < 0xE000) {
            fail("lone low surrogate");
          }
          appendUtf8(out, cp);
          break;
        }
        default:
          fail(std::string("unknown escape \\") + e);
      }
    }
  }

  JsonValue number() {
    std::size_t start = pos_;
    if (text_[pos_] == '-') ++pos_;
    auto digits = [&] {
      std::size_t s = pos_;
      while (pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '9') ++pos_;
      return pos_ - s;
    };
    if (pos_ < text_.size() && text_[pos_] == '0') {
      ++pos_;
    } else if (digits() == 0) {
      fail("a number needs digits");
    }
    bool integral = true;
    if (pos_ < text_.size() && text_[pos_] == '.') {
      ++pos_;
      integral = false;
      if (digits() == 0) fail("digits expected after '.'");
    }
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      ++pos_;
      integral = false;
      if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
      if (digits() == 0) fail("digits expected in the exponent");
    }
    const char* first = text_.data() + start;
    const char* last = text_.data() + pos_;
    if (integral) {
      long long i = 0;
      auto r = std::from_chars(first, last, i);
      if (r.ec == std::errc() && r.ptr == last) return JsonValue(i);
      // Too large for 64 bits: fall through and keep it as a double.
    }
    double d = 0;
    auto r = std::from_chars(first, last, d);
    if (r.ec == std::errc::result_out_of_range) fail("number out of the range of a double");
    if (r.ec != std::errc() || r.ptr != last) fail("unreadable number");
    return JsonValue(d);
  }

  std::string_view text_;
  std::size_t pos_ = 0;
};

}  // namespace

JsonValue parseJson(std::string_view text) { return Reader(text).document(); }

}  // namespace sutura
