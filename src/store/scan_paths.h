// Scans moved since their import (a survey's folder copied to another disk, renamed): the
// database keeps each scan's path, size and checksum, which coregistration checks before it
// refits anything; `bodyspace db relocate-scans` points the paths under one folder at another,
// once every file there is found to be the one that was fitted.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "store/sqlite.h"

namespace bodyspace::store {

/// Why `bytes` are not the scan fitted at import (its stored size and FNV-1a checksum), or empty.
std::string scan_bytes_change(const std::string& bytes, std::int64_t fitted_bytes, const std::string& fitted_hash);
/// The same for the file at `path`: "PATH: not found", "PATH: not a regular file", "PATH: <why>",
/// or the read's own error (which names the path); empty when it is the scan fitted.
std::string scan_file_change(const std::filesystem::path& path, std::int64_t fitted_bytes, const std::string& fitted_hash);
/// Problems a line each, the first 8 and how many more.
std::string listed_problems(const std::vector<std::string>& problems);

struct ScanRelocation {
  std::int64_t relocated = 0;  ///< scans whose path now lies under the new folder
};

/// Every scan whose stored path lies under `from` (a folder, absolute or relative to the current
/// directory) gets the same path under `to`, in one transaction, once each file there has the
/// size and FNV-1a checksum stored at import. \throw Error(input) naming each scan that is not
/// there or differs (nothing changed), or when no stored path lies under `from`.
ScanRelocation relocate_scans(Connection& db, const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace bodyspace::store
