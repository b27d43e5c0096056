#pragma once
// The words of an enumeration, declared once next to it: what scenes write, what `sutura
// help` lists, what messages print. A Data<E> field of such an enumeration parses exactly
// these words (framework/core/Data.h).
//
//   enum class Damping { Kinetic, Adaptive };
//   SUTURA_ENUM_WORDS(Damping, {Damping::Kinetic, "kinetic"}, {Damping::Adaptive, "adaptive"})
//
//   enumWord(Damping::Adaptive)  ->  "adaptive"
#include <span>
#include <string>
#include <type_traits>

namespace sutura {

template <class E>
struct EnumWord {
  E value;
  const char* word;
};

// An enumeration with a word table (found by argument-dependent lookup of enumWords(E)).
template <class E>
concept WordedEnum = std::is_enum_v<E> && requires(E e) {
  { enumWords(e) } -> std::convertible_to<std::span<const EnumWord<E>>>;
};

// The word of a value ("?" for a value missing from the table, which is a bug).
template <WordedEnum E>
const char* enumWord(E value) {
  for (const EnumWord<E>& w : enumWords(value))
    if (w.value == value) return w.word;
  return "?";
}

// "a|b|c", in the table's order.
template <WordedEnum E>
std::string enumWordList() {
  std::string s;
  for (const EnumWord<E>& w : enumWords(E{})) {
    if (!s.empty()) s += "|";
    s += w.word;
  }
  return s;
}

}  // namespace sutura

// Declares the word table of enumeration E, in E's namespace: one {value, "word"} per value.
#define SUTURA_ENUM_WORDS(E, ...)                                   \
  inline std::span<const ::sutura::EnumWord<E>> enumWords(E) {      \
    static constexpr ::sutura::EnumWord<E> words[] = {__VA_ARGS__}; \
    return words;                                                   \
  }
