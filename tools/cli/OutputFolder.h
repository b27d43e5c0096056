#pragma once
// A results folder that is never half-written: the run writes into a temporary sibling
// folder (".NAME.partial-PID"), which replaces the final folder only when commit() is
// called. Without commit() (an error, an exception) the temporary folder is removed and
// the final folder, new or old, is left as it was.
#include <filesystem>

namespace sutura::cli {

class OutputFolder {
 public:
  // Throws InputError when `finalDir` cannot be used: a file, the working directory or one
  // of its parents, or an existing folder that sutura did not write (no marker file).
  explicit OutputFolder(std::filesystem::path finalDir);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::filesystem::path& temporary() const { return temporary_; }
  const std::filesystem::path& final() const { return final_; }
  // Moves the temporary folder into place (replacing an earlier result).
  void commit();

  // The file every results folder holds; its presence lets a later run replace the folder.
  static constexpr const char* kMarkerFile = "run.json";

 private:
  std::filesystem::path final_, temporary_;
  bool committed_ = false;
};

}  // namespace sutura::cli
