#include "io/atomic_file.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace crater {

void writeFileAtomic(const std::string& file, const std::string& text) {
  // The process id in the temporary name: two processes writing one file never share it.
  const std::string tmp = file + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream o(tmp, std::ios::binary | std::ios::trunc);
    if (!o) throw std::runtime_error("cannot write " + tmp);
    o << text;
    if (!o.flush()) throw std::runtime_error("write failed: " + tmp);
  }
  std::filesystem::rename(tmp, file);
}

std::string readFile(const std::string& file) {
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

}  // namespace crater
