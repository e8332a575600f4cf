#include "workdir.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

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

void writeTextAtomic(const std::string& file, const std::string& text) {
  const std::string tmp = file + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream o(tmp, std::ios::binary | std::ios::trunc);
    if (!o) throw std::runtime_error("cannot write " + tmp);
    o << text;
    if (!o.flush()) throw std::runtime_error("write failed: " + tmp);
  }
  fs::rename(tmp, file);
}

std::string readText(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + file);
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}

std::string fileTail(const std::string& file, size_t max_bytes) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) return "";
  const auto size = size_t(in.tellg());
  const size_t start = size > max_bytes ? size - max_bytes : 0;
  in.seekg(std::streamoff(start));
  std::string s(size - start, '\0');
  in.read(s.data(), std::streamsize(s.size()));
  return s;
}

}  // namespace crater::sweep
