#pragma once
// The version of this build: the project's version (CMakeLists.txt) and the git commit it was built
// from (with "-dirty" when the work tree had uncommitted changes; "unknown" outside a git checkout).
// Written into every run's meta.json and printed by `swarmnav --version`.
namespace swarmnav::core {

const char* version();     ///< e.g. "0.1.0"
const char* git_commit();  ///< e.g. "d851ad4c0f3e" or "d851ad4c0f3e-dirty"

}  // namespace swarmnav::core
