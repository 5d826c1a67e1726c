// Whole-file reads and atomic writes: readers parse from memory, and writers never leave
// a half-written file behind (they write a temporary beside the target, then rename).
#pragma once
#include <filesystem>
#include <string>
#include <string_view>

namespace bodyspace {

/// Reads a whole file into memory.
/// \throw Error(input) naming the file when it does not exist or cannot be read.
std::string read_file(const std::filesystem::path& path);

/// Writes `bytes` to `path` atomically (temporary file in the same folder, then rename).
/// \throw Error(input) naming the file when it cannot be written.
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

}  // namespace bodyspace
