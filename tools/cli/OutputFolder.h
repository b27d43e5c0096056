#pragma once
// A results folder that is never half-written and never takes what is not sutura's: the
// run writes into a temporary sibling folder (".NAME.partial-HOST-PID"), which goes into
// place only when commit() is called. Without commit() (an error, an exception, Ctrl-C:
// InterruptCleanup.h) the temporary folder is removed and the final folder, new or old, is
// left as it was. Partial folders of processes of this host that no longer exist (killed
// with SIGKILL, a crashed machine) are removed by the next run into the same folder.
//
// The marker file (.sutura-results) is unmistakably sutura's: a first line naming the
// program and the format, then the files the run wrote. A folder that exists is used when
// it is empty, or when it has a valid marker; replacing it deletes only the files its
// marker lists (files a user added are kept). A folder holding the scene or any file the
// run read is refused.
#include <filesystem>
#include <string>
#include <vector>

namespace sutura::cli {

class OutputFolder {
 public:
  // Throws InputError when `finalDir` cannot be used: a file, the working directory or one
  // of its parents, a folder holding an input of the run, or an existing folder that is
  // not empty and has no valid sutura marker.
  explicit OutputFolder(std::filesystem::path finalDir);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::filesystem::path& temporary() const { return temporary_; }
  const std::filesystem::path& final() const { return final_; }
  // Writes the marker and moves the results into place (replacing sutura's earlier files).
  void commit();

  // The marker's first line.
  static constexpr const char* kMarkerHeader = "sutura results folder, format 1";
  // The files a valid marker lists; false when `folder` has no marker or not a valid one.
  static bool readMarker(const std::filesystem::path& folder, std::vector<std::string>& files);

 private:
  void refuseInputsInside() const;
  std::filesystem::path final_, temporary_;
  bool committed_ = false;
};

}  // namespace sutura::cli
