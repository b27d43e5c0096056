#include "framework/core/Messages.h"

#include <iostream>

#include "framework/base/PrintableText.h"
#include "framework/base/Progress.h"

namespace sutura {

const char* severityName(Severity severity) {
  switch (severity) {
    case Severity::Info:
      return "info";
    case Severity::Warning:
      return "warning";
    case Severity::Error:
      return "error";
  }
  return "?";
}

std::string Message::format() const {
  std::string s = std::string(severityName(severity)) + ": ";
  if (!where.text().empty()) s += where.text() + ": ";
  if (!component.empty()) s += component + ": ";
  // Text in messages often quotes files: never raw to a terminal, never unbounded.
  return printableMessage(s + text);
}

void Messages::add(Message message) {
  std::ostream* out = message.severity == Severity::Info ? infoStream_ : problemStream_;
  if (out) {
    Progress::clear();  // a redrawn progress line gives way to the message
    *out << message.format() << std::endl;
  }
  messages_.push_back(std::move(message));
}

void Messages::info(std::string text, SourceLocation where, std::string component) {
  add({Severity::Info, std::move(text), std::move(where), std::move(component)});
}
void Messages::warning(std::string text, SourceLocation where, std::string component) {
  add({Severity::Warning, std::move(text), std::move(where), std::move(component)});
}
void Messages::error(std::string text, SourceLocation where, std::string component) {
  add({Severity::Error, std::move(text), std::move(where), std::move(component)});
}

int Messages::count(Severity severity) const {
  int n = 0;
  for (const auto& m : messages_) n += m.severity == severity;
  return n;
}

void Messages::echoTo(std::ostream* info, std::ostream* problems) {
  infoStream_ = info;
  problemStream_ = problems;
}

Messages& Messages::fallback() {
  static Messages messages = [] {
    Messages m;
    m.echoTo(&std::cerr, &std::cerr);
    return m;
  }();
  return messages;
}

}  // namespace sutura
