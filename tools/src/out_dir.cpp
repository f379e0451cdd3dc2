#include "swarmnav/tools/out_dir.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cctype>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace swarmnav::tools {

namespace fs = std::filesystem;

namespace {
constexpr const char* kLockName = ".swarmnav.lock";
}

OutDir::OutDir(const std::string& path, bool force) : path_(path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec) throw std::runtime_error("cannot create the output folder " + path + ": " + ec.message());
  lock_file_ = (fs::path(path) / kLockName).string();
  fd_ = ::open(lock_file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot write in the output folder " + path);
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error("the output folder " + path +
                             " is in use by another swarmnav run; give another --out or wait for it to end");
  }
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(path, ec))
    if (e.path().filename() != kLockName) ++entries;
  if (entries == 0) return;
  if (!force) {
    const std::string msg = "the output folder " + path + " is not empty (" + std::to_string(entries) +
                            " entries from an earlier run); give another --out, or --force to empty it first";
    ::unlink(lock_file_.c_str());
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(msg);
  }
  for (const auto& e : fs::directory_iterator(path, ec))
    if (e.path().filename() != kLockName) fs::remove_all(e.path(), ec);
}

OutDir::~OutDir() {
  if (fd_ < 0) return;
  ::unlink(lock_file_.c_str());  // while still holding the lock: no other run can have taken it
  ::close(fd_);
}

std::string folder_name(const std::string& name) {
  std::string out = name.empty() ? std::string("run") : name;
  for (char& c : out)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  if (out.front() == '.') out.front() = '_';
  return out;
}

}  // namespace swarmnav::tools
