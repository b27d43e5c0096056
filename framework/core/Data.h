#pragma once
// Typed fields of a component. A field is declared once, with its XML name, default, help
// text, unit and constraint; parsing, checking, documentation and links all come from that
// declaration (the SOFA `initData` idea).
//
//   Data<double> mu{this, "mu", 1034.0, "Shear modulus", "Pa", Positive()};
//   RequiredData<std::string> slave{this, "slave", "Curve region that follows"};
//
// Parsing is strict: the whole attribute must be one value of the field's type ("1e-3x",
// "1 2" for a number, two numbers for a Vec3 are errors). A value "@path.field" links the
// field to another component's field of the same type: the field then reads its source.
// "@@text" is the literal text "@text".
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <typeinfo>
#include <vector>

#include "framework/base/EnumWords.h"
#include "framework/base/Error.h"
#include "framework/base/Types.h"

namespace sutura {

class Component;

// A file name as written in the scene, resolved against the folder of the scene file that
// wrote it (not the working directory). A default given in C++ resolves against the
// working directory.
class FilePath {
 public:
  FilePath() = default;
  FilePath(const char* text) : text_(text) {}  // NOLINT: implicit, for defaults
  FilePath(std::string text, std::string baseDir = {})
      : text_(std::move(text)), baseDir_(std::move(baseDir)) {}
  const std::string& text() const { return text_; }
  const std::string& baseDir() const { return baseDir_; }
  bool empty() const { return text_.empty(); }
  // Absolute, normalised path ("" when empty).
  std::string resolved() const;

 private:
  std::string text_;
  std::string baseDir_;
};

// Limits on a field's value, checked when parsed and again before init (so linked and
// overridden values are checked too). Numeric limits apply to every number of the value
// (each element of a vector); length limits to vectors, lists and text.
struct Constraint {
  std::optional<double> min, max;
  bool minExclusive = false, maxExclusive = false;
  std::optional<std::size_t> length;     // exact number of elements
  std::optional<std::size_t> minLength;  // at least this many elements / characters
  bool allowNonFinite = false;           // accept "inf", "-inf", "nan" for numbers

  bool empty() const { return !min && !max && !length && !minLength; }
  std::string describe() const;                  // "> 0", "in [0, 1]", "3 elements"
  std::string checkNumber(double v) const;       // "" when fine, else why not
  std::string checkLength(std::size_t n) const;  // "" when fine, else why not
};
Constraint Positive();                     // > 0
Constraint NonNegative();                  // >= 0
Constraint InRange(double lo, double hi);  // lo <= v <= hi
Constraint AtLeast(double lo);             // >= lo
Constraint AtMost(double hi);              // <= hi
Constraint Length(std::size_t n);          // exactly n elements
Constraint NonEmpty();                     // at least one element / character
Constraint AllowNonFinite();               // inf and nan are accepted
// Both constraints at once, e.g. `Positive() & Length(3)`.
Constraint operator&(Constraint a, const Constraint& b);

// Everything a parser needs beyond the text.
struct ParseContext {
  std::string baseDir;  // folder of the scene file the text comes from
};

// How a value type is parsed, printed and checked. Specialise for more types.
//   static std::string typeName();
//   static std::optional<std::string> parse(std::string_view text, T& out, const ParseContext&);  // error or
//   nullopt static std::string print(const T&); static std::string check(const T&, const Constraint&);  // ""
//   when fine
template <class T>
struct DataTraits;

template <>
struct DataTraits<double> {
  static std::string typeName() { return "number"; }
  static std::optional<std::string> parse(std::string_view text, double& out, const ParseContext&);
  static std::string print(const double& v);
  static std::string check(const double& v, const Constraint& c);
};
template <>
struct DataTraits<int> {
  static std::string typeName() { return "integer"; }
  static std::optional<std::string> parse(std::string_view text, int& out, const ParseContext&);
  static std::string print(const int& v);
  static std::string check(const int& v, const Constraint& c);
};
template <>
struct DataTraits<bool> {
  static std::string typeName() { return "boolean (true/false/1/0)"; }
  static std::optional<std::string> parse(std::string_view text, bool& out, const ParseContext&);
  static std::string print(const bool& v) { return v ? "true" : "false"; }
  static std::string check(const bool&, const Constraint&) { return {}; }
};
template <>
struct DataTraits<std::string> {
  static std::string typeName() { return "text"; }
  static std::optional<std::string> parse(std::string_view text, std::string& out, const ParseContext&);
  static std::string print(const std::string& v) { return v; }
  static std::string check(const std::string& v, const Constraint& c);
};
template <>
struct DataTraits<Vec3> {
  static std::string typeName() { return "3 numbers"; }
  static std::optional<std::string> parse(std::string_view text, Vec3& out, const ParseContext&);
  static std::string print(const Vec3& v);
  static std::string check(const Vec3& v, const Constraint& c);
};
template <>
struct DataTraits<std::vector<double>> {
  static std::string typeName() { return "list of numbers"; }
  static std::optional<std::string> parse(std::string_view text, std::vector<double>& out,
                                          const ParseContext&);
  static std::string print(const std::vector<double>& v);
  static std::string check(const std::vector<double>& v, const Constraint& c);
};
template <>
struct DataTraits<std::vector<int>> {
  static std::string typeName() { return "list of integers"; }
  static std::optional<std::string> parse(std::string_view text, std::vector<int>& out, const ParseContext&);
  static std::string print(const std::vector<int>& v);
  static std::string check(const std::vector<int>& v, const Constraint& c);
};
template <>
struct DataTraits<std::vector<std::string>> {
  static std::string typeName() { return "list of words"; }
  static std::optional<std::string> parse(std::string_view text, std::vector<std::string>& out,
                                          const ParseContext&);
  static std::string print(const std::vector<std::string>& v);
  static std::string check(const std::vector<std::string>& v, const Constraint& c);
};
// One word of `words` (strict, with "did you mean"): its index, or the error.
std::optional<std::string> parseWord(std::string_view text, const std::vector<std::string>& words,
                                     std::size_t& index);

// An enumeration with a word table (SUTURA_ENUM_WORDS, framework/base/EnumWords.h): the
// scene writes one of its words, `sutura help` lists them.
template <WordedEnum E>
struct DataTraits<E> {
  static std::string typeName() { return "one of " + enumWordList<E>(); }
  static std::optional<std::string> parse(std::string_view text, E& out, const ParseContext&) {
    std::vector<std::string> words;
    for (const EnumWord<E>& w : enumWords(E{})) words.emplace_back(w.word);
    std::size_t index = 0;
    if (auto error = parseWord(text, words, index)) return error;
    out = enumWords(E{})[index].value;
    return std::nullopt;
  }
  static std::string print(const E& v) { return enumWord(v); }
  static std::string check(const E&, const Constraint&) { return {}; }
};
template <>
struct DataTraits<FilePath> {
  static std::string typeName() { return "file path"; }
  static std::optional<std::string> parse(std::string_view text, FilePath& out, const ParseContext&);
  static std::string print(const FilePath& v) { return v.text(); }
  static std::string check(const FilePath& v, const Constraint& c);
};

// The untyped face of a field: what the loader, linker and documentation use.
class BaseData {
 public:
  BaseData(Component* owner, std::string name, std::string help, std::string unit, bool required,
           Constraint constraint);
  virtual ~BaseData() = default;
  BaseData(const BaseData&) = delete;
  BaseData& operator=(const BaseData&) = delete;

  const std::string& name() const { return name_; }
  const std::string& help() const { return help_; }
  const std::string& unit() const { return unit_; }
  bool isRequired() const { return required_; }
  // Given in the scene, by --set, by setValue(), or linked.
  bool isSet() const { return set_; }
  Component* owner() const { return owner_; }
  const Constraint& constraint() const { return constraint_; }

  virtual std::string typeName() const = 0;     // "number", "link to MeshProvider", ...
  virtual std::string defaultText() const = 0;  // "" when the field has no default
  virtual std::string valueText() const = 0;
  virtual bool hasDefault() const = 0;
  virtual bool isComponentLink() const { return false; }  // Link<T>, not a value field

  // A component whose inherited field means something more specific (RequiredPlugin's
  // "name" is the library) says so here, in its constructor.
  void setHelp(std::string help) { help_ = std::move(help); }

  // --- framework use (loader, linker) ---
  // Reads an attribute (or --set) value; a "@..." text becomes a pending field link.
  // Throws InputError naming `where`, the owner's path and the field.
  void read(const std::string& text, const SourceLocation& where, const ParseContext& context);
  // Where the value was last given ("" file when from C++).
  const SourceLocation& givenAt() const { return givenAt_; }
  // The "@..." text of a field link, without the '@' ("" when the field is not linked).
  const std::string& fieldLinkPath() const { return fieldLinkPath_; }
  // The field this one reads from, after linking (nullptr when not linked).
  virtual const BaseData* source() const = 0;
  // Binds the field link; false when the source has another type.
  virtual bool bindSource(const BaseData& source) = 0;
  // Constraint check on the value the field reads now ("" when fine).
  virtual std::string checkValue() const = 0;

 protected:
  virtual std::optional<std::string> parseValue(std::string_view text, const ParseContext& context) = 0;
  void markSet() { set_ = true; }
  void clearFieldLink() { fieldLinkPath_.clear(); }

 private:
  Component* owner_;
  std::string name_, help_, unit_;
  bool required_;
  Constraint constraint_;
  bool set_ = false;
  std::string fieldLinkPath_;
  SourceLocation givenAt_;
};

template <class T>
class Data : public BaseData {
 public:
  Data(Component* owner, const char* name, T defaultValue, std::string help, std::string unit = {},
       Constraint constraint = {})
      : BaseData(owner, name, std::move(help), std::move(unit), false, std::move(constraint)),
        value_(defaultValue),
        default_(std::move(defaultValue)),
        hasDefault_(true) {}
  Data(Component* owner, const char* name, T defaultValue, std::string help, Constraint constraint)
      : Data(owner, name, std::move(defaultValue), std::move(help), std::string(), std::move(constraint)) {}

  // The value: the source's when linked to another field.
  // (A loop, not a recursion: a long chain of field links cannot overflow the stack.)
  const T& value() const {
    const Data<T>* d = this;
    while (d->source_) d = d->source_;
    return d->value_;
  }
  const T& operator()() const { return value(); }
  // Sets the value from C++ (cuts a field link).
  void setValue(T v) {
    value_ = std::move(v);
    source_ = nullptr;
    clearFieldLink();
    markSet();
  }
  const T& defaultValue() const { return default_; }
  // Replaces the default; the value too when the field was not set. isSet() stays as it is.
  void setDefault(T v) {
    if (!isSet()) value_ = v;
    default_ = std::move(v);
    hasDefault_ = true;
  }

  std::string typeName() const override { return DataTraits<T>::typeName(); }
  std::string defaultText() const override {
    return hasDefault_ ? DataTraits<T>::print(default_) : std::string();
  }
  std::string valueText() const override { return DataTraits<T>::print(value()); }
  bool hasDefault() const override { return hasDefault_; }
  const BaseData* source() const override { return source_; }
  bool bindSource(const BaseData& source) override {
    auto* typed = dynamic_cast<const Data<T>*>(&source);
    if (!typed) return false;
    source_ = typed;
    markSet();
    return true;
  }
  std::string checkValue() const override { return DataTraits<T>::check(value(), constraint()); }

 protected:
  struct NoDefault {};
  Data(Component* owner, const char* name, NoDefault, std::string help, std::string unit,
       Constraint constraint)
      : BaseData(owner, name, std::move(help), std::move(unit), true, std::move(constraint)),
        value_(zero()),
        default_(zero()) {}
  std::optional<std::string> parseValue(std::string_view text, const ParseContext& context) override {
    T parsed = value_;
    if (auto error = DataTraits<T>::parse(text, parsed, context)) return error;
    value_ = std::move(parsed);
    source_ = nullptr;
    return std::nullopt;
  }

 private:
  static T zero() {
    if constexpr (std::is_same_v<T, Vec3>)
      return Vec3::Zero();
    else
      return T{};
  }
  T value_;
  T default_;
  bool hasDefault_ = false;
  const Data<T>* source_ = nullptr;
};

// A field without default: the scene must set it (checked before linking).
template <class T>
class RequiredData : public Data<T> {
 public:
  RequiredData(Component* owner, const char* name, std::string help, std::string unit = {},
               Constraint constraint = {})
      : Data<T>(owner, name, typename Data<T>::NoDefault{}, std::move(help), std::move(unit),
                std::move(constraint)) {}
  RequiredData(Component* owner, const char* name, std::string help, Constraint constraint)
      : RequiredData(owner, name, std::move(help), std::string(), std::move(constraint)) {}
};

// Readable name of a C++ type, without the "sutura::" prefix (for messages).
std::string readableTypeName(const std::type_info& type);

}  // namespace sutura
