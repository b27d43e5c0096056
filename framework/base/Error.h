#pragma once
// Errors that reach the user. Every error a user can cause names where it comes from:
// the file and line, the component's path and the field, when they are known.
#include <stdexcept>
#include <string>

namespace sutura {

struct SourceLocation {
  std::string file;  // empty when not from a file (command line, generated)
  int line = 0;      // 1-based; 0 when unknown
  std::string text() const {
    return file.empty() ? std::string() : (line > 0 ? file + ":" + std::to_string(line) : file);
  }
};

// Bad input: scenes, meshes, parameters. Exit code 1.
class InputError : public std::runtime_error {
 public:
  // `component` is how the component is named in messages (Component::label(), or a path).
  InputError(std::string message, SourceLocation where = {}, std::string component = {},
             std::string field = {})
      : std::runtime_error(compose(message, where, component, field)),
        message_(std::move(message)),
        where_(std::move(where)),
        component_(std::move(component)),
        field_(std::move(field)) {}
  const std::string& message() const { return message_; }
  const SourceLocation& where() const { return where_; }
  const std::string& component() const { return component_; }
  const std::string& field() const { return field_; }

 private:
  static std::string compose(const std::string& m, const SourceLocation& w, const std::string& c,
                             const std::string& f) {
    std::string s;
    if (!w.text().empty()) s += w.text() + ": ";
    // "scene.xml:12: NeoHookean 'tissue' field 'mu': '1e-3x' is not a number"
    if (!c.empty())
      s += c + (f.empty() ? std::string() : " field '" + f + "'") + ": ";
    else if (!f.empty())
      s += "field '" + f + "': ";
    return s + m;
  }
  std::string message_;
  SourceLocation where_;
  std::string component_, field_;
};

// A mesh file or mesh description that cannot be used (truncated, bad indices, inverted elements).
class MeshError : public InputError {
 public:
  using InputError::InputError;
};

// A solver that stopped without meeting its tolerance. Exit code 3.
class ConvergenceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sutura
