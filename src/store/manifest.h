// Import manifests: CSV with a header. Required columns subject, sex, age_years, height_m,
// weight_kg; optional ethnicity; then either `fitted` (a body in template topology) or
// `scan` (fitted on import: from the template with its `markers`, or with a model, named by a
// `model` column or the import's option, with or without markers); any other column becomes a free attribute of
// the subject. Fields may be double-quoted ("a, b" and "" for a quote). Relative paths are
// relative to the manifest's folder.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "store/catalogue.h"

namespace bodyspace::store {

struct ManifestRow {
  int line = 0;                 ///< 1-based line in the file (the header is line 1)
  std::string subject;          ///< as given, for messages (may be empty when the row is bad)
  std::string error;            ///< why the row cannot be imported; empty when it can
  SubjectRecord record;
  std::optional<std::filesystem::path> fitted, scan, markers;
  std::string model;            ///< the model to fit the scan with (empty: the import's, or none)
};

struct Manifest {
  std::filesystem::path path;
  std::vector<ManifestRow> rows;
};

/// One part of a manifest cut into `count` for fitting on many machines (import --shard I/N,
/// one Slurm array task each). Shard `index` (1-based, as array tasks are numbered) holds a
/// contiguous run of the rows, so the shards merged in order give the rows in manifest order;
/// the cut depends only on the number of rows, so every rerun of a shard gets the same rows.
struct Shard {
  int index = 1, count = 1;
};
/// Reads "I/N" (1 <= I <= N). \throw Error(usage) naming the text otherwise.
Shard parse_shard(std::string_view text);
/// The rows [first, last) of `rows` that shard `s` holds; they differ in size by at most one.
std::pair<size_t, size_t> shard_rows(size_t rows, Shard s);

/// Splits one CSV line into fields. \throw Error(input) on an unterminated quote.
std::vector<std::string> split_csv_line(std::string_view line, const std::string& where);

/// Reads and checks a manifest. Problems with the file as a whole (unreadable, no header,
/// a required column missing, neither a `fitted` nor a `scan` column) throw
/// Error(input) naming the file; problems with one row are kept in that row's `error`.
Manifest read_manifest(const std::filesystem::path& path);
/// The same from the file's text (`path` names it in errors; relative paths are under its folder).
Manifest parse_manifest(std::string_view text, const std::filesystem::path& path);

}  // namespace bodyspace::store
