#pragma once
// A small ordered JSON value with a writer that keeps doubles round-trip exact, and a
// strict reader (for tests, and for tools that read metrics.json back).
// Why our own: output files are compared across runs and by the regression tests, so key
// order must be the insertion order and every double must survive a write/read cycle.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace sutura {

class JsonValue;

// Keys keep the order in which they were first set; setting an existing key replaces its value.
class JsonObject {
 public:
  JsonObject() = default;
  JsonObject& set(const std::string& key, JsonValue value);
  bool contains(const std::string& key) const;
  const JsonValue& at(const std::string& key) const;  // throws std::out_of_range naming the key
  JsonValue& at(const std::string& key);
  // The object under `key`, created empty (or replacing a non-object) when missing.
  JsonObject& child(const std::string& key);
  const std::vector<std::pair<std::string, JsonValue>>& items() const { return items_; }
  std::size_t size() const { return items_.size(); }
  bool empty() const { return items_.empty(); }

 private:
  std::vector<std::pair<std::string, JsonValue>> items_;
};

using JsonArray = std::vector<JsonValue>;

class JsonValue {
 public:
  enum class Type { Null, Bool, Integer, Number, String, Array, Object };

  JsonValue() = default;
  JsonValue(std::nullptr_t) {}
  JsonValue(bool b) : type_(Type::Bool), bool_(b) {}
  JsonValue(int i) : type_(Type::Integer), int_(i) {}
  JsonValue(long i) : type_(Type::Integer), int_(i) {}
  JsonValue(long long i) : type_(Type::Integer), int_(i) {}
  JsonValue(unsigned i) : type_(Type::Integer), int_(i) {}
  JsonValue(unsigned long i) : type_(Type::Integer), int_(static_cast<long long>(i)) {}
  JsonValue(double d) : type_(Type::Number), number_(d) {}  // non-finite refused when written
  JsonValue(const char* s) : type_(Type::String), string_(s) {}
  JsonValue(std::string s) : type_(Type::String), string_(std::move(s)) {}
  JsonValue(std::string_view s) : type_(Type::String), string_(s) {}
  JsonValue(JsonArray a);
  JsonValue(JsonObject o);
  JsonValue(const JsonValue& other);
  JsonValue(JsonValue&&) noexcept = default;
  JsonValue& operator=(const JsonValue& other);
  JsonValue& operator=(JsonValue&&) noexcept = default;
  ~JsonValue();

  Type type() const { return type_; }
  bool isNull() const { return type_ == Type::Null; }
  bool isNumeric() const { return type_ == Type::Integer || type_ == Type::Number; }
  bool asBool() const;
  long long asInteger() const;
  double asDouble() const;  // Integer or Number
  const std::string& asString() const;
  const JsonArray& asArray() const;
  JsonArray& asArray();
  const JsonObject& asObject() const;
  JsonObject& asObject();

 private:
  Type type_ = Type::Null;
  bool bool_ = false;
  long long int_ = 0;
  double number_ = 0;
  std::string string_;
  std::unique_ptr<JsonArray> array_;
  std::unique_ptr<JsonObject> object_;
};

// Thrown for a value JSON cannot carry (NaN, infinity) and for unreadable JSON text.
class JsonError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Shortest decimal text that reads back to exactly `d` (std::to_chars). Throws JsonError
// for NaN and infinities, naming `where` (a key path) when given.
std::string formatDouble(double d, const std::string& where = {});

// JSON text. indent > 0: one member per line, nested by `indent` spaces; 0: one line.
// Throws JsonError naming the key path of the first non-finite number.
std::string toJson(const JsonValue& value, int indent = 2);

// Strict reader (RFC 8259, no comments, no trailing commas). Throws JsonError with the
// line and column of the problem.
JsonValue parseJson(std::string_view text);

}  // namespace sutura
