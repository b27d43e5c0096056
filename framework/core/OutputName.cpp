#include "framework/core/OutputName.h"

#include "framework/base/PrintableText.h"

namespace sutura {

std::string outputNameProblem(std::string_view name) {
  const std::string shown = "'" + printableText(name) + "'";
  if (name.empty()) return "an output file name cannot be empty";
  if (name.size() > 200) return "output file name " + shown + " is longer than 200 characters";
  if (name.find('/') != std::string_view::npos || name.find('\\') != std::string_view::npos)
    return "output file name " + shown +
           " must be a plain file name without '/': every output goes into the results folder";
  if (name == "." || name == ".." || name.front() == '.')
    return "output file name " + shown + " may not start with '.'";
  for (char c : name)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      return "output file name " + shown + " contains control characters";
  if (name == kRunRecordFile)
    return std::string("output file name ") + shown + " is kept for the run's record";
  return {};
}

}  // namespace sutura
