#include "common/file_util.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>

#include "common/errors.h"

namespace bodyspace {

std::string read_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw_input(path.string() + ": is a directory, not a file");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw_input(path.string() + ": cannot open: " + std::strerror(errno));
  std::string bytes;
  if (std::fseek(f, 0, SEEK_END) == 0) {
    const long size = std::ftell(f);
    if (size > 0) bytes.resize(static_cast<size_t>(size));
    std::fseek(f, 0, SEEK_SET);
  }
  const size_t got = bytes.empty() ? 0 : std::fread(bytes.data(), 1, bytes.size(), f);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) throw_input(path.string() + ": read error");
  bytes.resize(got);
  return bytes;
}

void write_file_atomic(const std::filesystem::path& path, std::string_view bytes) {
  // The temporary's name is unique per process and call so that parallel writers of
  // different files in one folder never collide.
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  const std::filesystem::path tmp =
      path.string() + ".tmp-" + std::to_string(rng() & 0xffffffffu);
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw_input(path.string() + ": cannot write: " + std::strerror(errno));
  const size_t put = bytes.empty() ? 0 : std::fwrite(bytes.data(), 1, bytes.size(), f);
  const bool ok = put == bytes.size() && std::fflush(f) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) {
    std::remove(tmp.c_str());
    throw_input(path.string() + ": write failed (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw_input(path.string() + ": cannot replace: " + ec.message());
  }
}

}  // namespace bodyspace
