#include "app/export.h"

#include <cctype>
#include <nlohmann/json.hpp>

#include "app/sound_fits.h"
#include "common/errors.h"
#include "mesh/mesh_file.h"

namespace bodyspace::app {
// The records and codecs the export reads.
using namespace store;
namespace {
// A subject id becomes a file name: anything but letters, digits, '-', '_' and '.' is '_'.
std::string file_stem(const std::string& subject) {
  std::string s = subject;
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  if (s.empty() || s[0] == '.') s = "_" + s;
  return s;
}
}  // namespace

mesh::Mesh subject_body(const Connection& db, CodecCache& codecs, const std::string& subject) {
  Statement st = db.prepare("SELECT fit_id, template_id FROM bodies WHERE subject = ?");
  st.bind(1, subject);
  if (!st.step()) {
    if (find_subject(db, subject))
      throw Error(ErrorKind::database, db.path().string() + ": subject '" + subject + "' has no fit");
    throw Error(ErrorKind::database, db.path().string() + ": no subject '" + subject + "'");
  }
  const std::int64_t fit = st.int64(0), tmpl = st.int64(1);
  return template_mesh(codecs.template_record(tmpl), load_fit_positions(db, codecs, fit));
}

void export_subject(const Connection& db, const std::string& subject, const std::filesystem::path& out) {
  CodecCache codecs(db);
  mesh::write_mesh(subject_body(db, codecs, subject), out);
}

ExportSummary export_fits(const Connection& db, const Conditions& conditions, const std::string& where,
                          const std::filesystem::path& dir, const std::string& extension, bool skip_damaged) {
  if (extension != ".ply" && extension != ".obj" && extension != ".drc")
    throw_usage("unknown export format '" + extension + "' (expected .ply, .obj or .drc)");
  ExportSummary summary;
  const std::vector<std::int64_t> fit_ids = sound_fits(db, conditions.fit_ids_where(where), skip_damaged, summary.skipped);
  // The ids are bound as one JSON array: no text of the caller's becomes SQL here.
  Statement st = db.prepare(
      "SELECT s.external_id, f.id, f.template_id FROM json_each(?) j JOIN fits f ON f.id = j.value "
      "JOIN subjects s ON s.id = f.subject_id ORDER BY j.key");
  st.bind(1, nlohmann::json(fit_ids).dump());
  if (std::filesystem::exists(dir) && !std::filesystem::is_directory(dir))
    throw_usage(dir.string() + ": exists and is not a folder (the bodies are written into a folder)");
  std::filesystem::create_directories(dir);
  CodecCache codecs(db);
  int& written = summary.written;
  while (st.step()) {
    const std::string subject = st.text(0);
    mesh::write_mesh(template_mesh(codecs.template_record(st.int64(2)), load_fit_positions(db, codecs, st.int64(1))),
                     dir / (file_stem(subject) + extension));
    ++written;
  }
  if (written != static_cast<int>(fit_ids.size()))
    throw Error(ErrorKind::database, db.path().string() + ": " +
                                         std::to_string(fit_ids.size() - static_cast<size_t>(written)) +
                                         " of the selected fits are not in the database");
  return summary;
}

}  // namespace bodyspace::app
