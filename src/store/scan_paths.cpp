#include "store/scan_paths.h"

#include <utility>

#include "common/errors.h"
#include "common/file_util.h"
#include "common/hash.h"

namespace bodyspace::store {

std::string scan_bytes_change(const std::string& bytes, std::int64_t fitted_bytes, const std::string& fitted_hash) {
  if (static_cast<std::int64_t>(bytes.size()) != fitted_bytes)
    return std::to_string(bytes.size()) + " bytes, fitted from " + std::to_string(fitted_bytes);
  if (fnv1a64_hex(bytes) != fitted_hash) return "its bytes changed since it was fitted (FNV-1a " + fitted_hash + " then)";
  return {};
}

std::string scan_file_change(const std::filesystem::path& path, std::int64_t fitted_bytes, const std::string& fitted_hash) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) return path.string() + ": not found";
  if (!std::filesystem::is_regular_file(status)) return path.string() + ": not a regular file";
  try {
    const std::string why = scan_bytes_change(read_file(path), fitted_bytes, fitted_hash);
    return why.empty() ? why : path.string() + ": " + why;
  } catch (const Error& e) {
    return e.what();  // names the path
  }
}

std::string listed_problems(const std::vector<std::string>& problems) {
  std::string list;
  for (std::size_t i = 0; i < problems.size() && i < 8; ++i) list += "\n  " + problems[i];
  if (problems.size() > 8) list += "\n  and " + std::to_string(problems.size() - 8) + " more";
  return list;
}

ScanRelocation relocate_scans(Connection& db, const std::filesystem::path& from, const std::filesystem::path& to) {
  const std::filesystem::path old_root = std::filesystem::absolute(from).lexically_normal();
  const std::filesystem::path new_root = std::filesystem::absolute(to).lexically_normal();
  struct Move {
    std::int64_t id = 0;
    std::string subject, path, hash;
    std::int64_t bytes = 0;
    std::filesystem::path moved;
  };
  std::vector<Move> moves;
  {
    Statement st = db.prepare(
        "SELECT sc.id, s.external_id, sc.source_path, sc.source_hash, sc.source_bytes FROM scans sc JOIN subjects s ON s.id = sc.subject_id "
        "ORDER BY sc.id");
    while (st.step("reading the scans")) {
      // Imports before absolute paths were stored kept them as given (relative to where the
      // import ran): taken here from the current directory, as db register reads them.
      const std::filesystem::path stored = std::filesystem::absolute(st.text(2)).lexically_normal();
      const std::filesystem::path rel = stored.lexically_relative(old_root);
      if (rel.empty() || *rel.begin() == "..") continue;  // not under the old folder
      moves.push_back({st.int64(0), st.text(1), st.text(2), st.text(3), st.int64(4), (new_root / rel).lexically_normal()});
    }
  }
  if (moves.empty()) throw_input("no stored scan lies under " + old_root.string() + " (db info counts them; their paths are as the import stored them)");
  std::vector<std::string> problems;
  for (const Move& m : moves)
    if (const std::string why = scan_file_change(m.moved, m.bytes, m.hash); !why.empty()) problems.push_back("subject '" + m.subject + "': " + why);
  if (!problems.empty())
    throw_input(std::to_string(problems.size()) + " of the " + std::to_string(moves.size()) + " scans under " + old_root.string() +
                " are not where they would be under " + new_root.string() + " (nothing changed):" + listed_problems(problems));
  Transaction tx(db);
  Statement up = db.prepare("UPDATE scans SET source_path = ? WHERE id = ?");
  for (const Move& m : moves) {
    up.bind(1, m.moved.string()).bind(2, m.id);
    up.run("relocating the scan of subject '" + m.subject + "'");
    up.reset();
  }
  tx.commit();
  return {static_cast<std::int64_t>(moves.size())};
}

}  // namespace bodyspace::store
