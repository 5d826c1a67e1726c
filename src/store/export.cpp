#include "store/export.h"
#include <cctype>

#include "common/errors.h"
#include "mesh/mesh_file.h"

namespace bodyspace::store {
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
    if (find_subject(db, subject)) throw Error(ErrorKind::database, db.path().string() + ": subject '" + subject + "' has no fit");
    throw Error(ErrorKind::database, db.path().string() + ": no subject '" + subject + "'");
  }
  const std::int64_t fit = st.int64(0), tmpl = st.int64(1);
  return template_mesh(codecs.template_record(tmpl), load_fit_positions(db, codecs, fit));
}

void export_subject(const Connection& db, const std::string& subject, const std::filesystem::path& out) {
  CodecCache codecs(db);
  mesh::write_mesh(subject_body(db, codecs, subject), out);
}

int export_selection(const Connection& db, const std::string& where, const std::filesystem::path& dir,
                     const std::string& extension) {
  if (extension != ".ply" && extension != ".obj" && extension != ".drc")
    throw_usage("unknown export format '" + extension + "' (expected .ply, .obj or .drc)");
  // The expression is the user's own SQL over their own database, opened read-only by the CLI;
  // prepare() refuses a second statement smuggled in after it.
  Statement st = db.prepare("SELECT subject, fit_id, template_id FROM bodies" + (where.empty() ? std::string() : " WHERE " + where) +
                            " ORDER BY subject_id");
  std::filesystem::create_directories(dir);
  CodecCache codecs(db);
  int written = 0;
  while (st.step()) {
    const std::string subject = st.text(0);
    mesh::write_mesh(template_mesh(codecs.template_record(st.int64(2)), load_fit_positions(db, codecs, st.int64(1))),
                     dir / (file_stem(subject) + extension));
    ++written;
  }
  return written;
}

}  // namespace bodyspace::store
