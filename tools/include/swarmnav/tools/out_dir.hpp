#pragma once
// The output folder of a run, study or sweep (--out): never silently mixed with another's files.
// - An existing folder that is not empty is refused, unless `force`, which empties it first.
// - A folder in use by another swarmnav process is refused (an advisory lock on DIR/.swarmnav.lock,
//   held by the OutDir object and removed with it).
#include <string>

namespace swarmnav::tools {

class OutDir {
 public:
  /// Creates `path` (and parents), takes its lock, checks that it is empty (or empties it with
  /// force). Throws std::runtime_error naming the folder and what to do.
  OutDir(const std::string& path, bool force);
  ~OutDir();
  OutDir(const OutDir&) = delete;
  OutDir& operator=(const OutDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string lock_file_;
  int fd_ = -1;
};

/// A scenario name as a folder name: letters, digits, '-', '_' and '.' kept, anything else
/// (a '/', a space) becomes '_', and a leading '.' too (no hidden folder, no "..").
std::string folder_name(const std::string& name);

}  // namespace swarmnav::tools
