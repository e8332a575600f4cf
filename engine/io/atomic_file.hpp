#pragma once
/// @file atomic_file.hpp
/// @brief Whole files written atomically (a temporary name in the same folder, then rename), so
/// that a reader (the sweep driver, a resumed run) never sees half a file, and small file reads.
/// Shared by the engine's outputs and the sweep's work folders.
#include <string>

namespace crater {

/// Write text to `file` atomically.
void writeFileAtomic(const std::string& file, const std::string& text);
/// The whole file; throws when it cannot be read.
std::string readFile(const std::string& file);
/// The last `max_bytes` of a file ("" if absent).
std::string fileTail(const std::string& file, size_t max_bytes);

}  // namespace crater
