// Atomic run directories: every file of a run is written into a temporary sibling
// directory, which is renamed to the requested name only when the run is complete. A run
// that fails leaves nothing behind; an existing directory of the same kind (one holding the
// marker file: result.json for a run, simulate.json for `frdp simulate`'s output) is
// replaced, any other existing path is refused.
//
//   RunDir dir("runs/acc");            // validates, creates runs/.acc.tmp-<pid>
//   WriteNpy(dir.Path("F.npy"), ...);
//   dir.Commit();                      // rename to runs/acc
#pragma once

#include <string>

namespace frdp {

class RunDir {
 public:
  explicit RunDir(const std::string& final_path, std::string marker = "result.json");
  /// Throws UserError if `final_path` could not be written as a directory of this kind (it
  /// exists and does not hold `marker`). Lets a command refuse before it computes.
  static void ValidateTarget(const std::string& final_path,
                             const std::string& marker = "result.json");
  ~RunDir();  // removes the temporary directory unless committed
  RunDir(const RunDir&) = delete;
  RunDir& operator=(const RunDir&) = delete;

  /// Path of a file inside the (temporary) directory.
  std::string Path(const std::string& name) const;
  const std::string& final_path() const { return final_; }
  void Commit();

 private:
  std::string final_, tmp_, marker_;
  bool committed_ = false;
};

/// True if `path` resolves (symbolic links and "..", followed as far as they exist) to
/// `dir` itself or to something inside it.
bool IsInsideDirectory(const std::string& path, const std::string& dir);

/// Writes `text` to `path` atomically (temporary file "PATH.tmp-PID", then rename). The
/// temporaries of `path` that killed processes left are removed first.
void WriteFileAtomic(const std::string& path, const std::string& text);

}  // namespace frdp
