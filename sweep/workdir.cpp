#include "workdir.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>

namespace crater::sweep {

namespace fs = std::filesystem;

Workdir::Workdir(const std::string& dir, const std::string& study_file, const std::string& study_name) {
  fs::path p = dir.empty() ? fs::path(study_file).parent_path() / study_name : fs::path(dir);
  root_ = fs::absolute(p).lexically_normal().string();
  if (root_.size() > 1 && root_.back() == '/') root_.pop_back();
}

bool Workdir::lockDriver() {
  fs::create_directories(root_);
  lock_fd_ = ::open((root_ + "/driver.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  return lock_fd_ >= 0 && ::flock(lock_fd_, LOCK_EX | LOCK_NB) == 0;
}

bool Workdir::driverAlive() const {
  if (lock_fd_ >= 0) return true;
  const int fd = ::open((root_ + "/driver.lock").c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0;
  ::close(fd);
  return held;
}

}  // namespace crater::sweep
