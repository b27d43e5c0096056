#pragma once
// Messages to the user, with severity, where in the scene they come from and which
// component sent them. A scene owns one Messages; the command line echoes them as they come.
#include <iosfwd>
#include <string>
#include <vector>

#include "framework/base/Error.h"

namespace sutura {

enum class Severity { Info, Warning, Error };
const char* severityName(Severity severity);  // "info", "warning", "error"

struct Message {
  Severity severity = Severity::Info;
  std::string text;
  SourceLocation where;
  std::string component;  // path, e.g. "/suture/NeoHookean"
  // "warning: scene.xml:12: /suture/NeoHookean: text"
  std::string format() const;
};

class Messages {
 public:
  void add(Message message);
  void info(std::string text, SourceLocation where = {}, std::string component = {});
  void warning(std::string text, SourceLocation where = {}, std::string component = {});
  void error(std::string text, SourceLocation where = {}, std::string component = {});

  const std::vector<Message>& all() const { return messages_; }
  int count(Severity severity) const;
  // Every message from now on is also written to `info` (Info) or `problems` (Warning, Error)
  // as it arrives; nullptr stops echoing that kind.
  void echoTo(std::ostream* info, std::ostream* problems);
  // Messages of components that belong to no scene (e.g. built in a unit test): stderr.
  static Messages& fallback();

 private:
  std::vector<Message> messages_;
  std::ostream* infoStream_ = nullptr;
  std::ostream* problemStream_ = nullptr;
};

}  // namespace sutura
