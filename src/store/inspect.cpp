#include "store/inspect.h"

#include <cmath>
#include <filesystem>

#include "common/errors.h"
#include "common/progress.h"
#include "store/catalogue.h"
#include "store/measurements.h"
#include "store/models.h"

namespace bodyspace::store {

DatabaseInfo database_info(const Connection& db) {
  DatabaseInfo i;
  i.path = db.path().string();
  std::error_code ec;
  i.file_bytes = static_cast<std::int64_t>(std::filesystem::file_size(db.path(), ec));
  i.schema_version = static_cast<int>(db.scalar("PRAGMA user_version"));
  i.templates = db.scalar("SELECT count(*) FROM templates");
  i.subjects = db.scalar("SELECT count(*) FROM subjects");
  i.scans = db.scalar("SELECT count(*) FROM scans");
  i.fits = db.scalar("SELECT count(*) FROM fits");
  i.models = db.scalar("SELECT count(*) FROM models");
  i.female = db.scalar("SELECT count(*) FROM subjects WHERE sex = 'F'");
  i.male = db.scalar("SELECT count(*) FROM subjects WHERE sex = 'M'");
  Statement st = db.prepare("SELECT coalesce(avg(length(positions)), 0), coalesce(max(max_error_m), 0) FROM fits");
  if (st.step()) i.fit_bytes_mean = st.real(0), i.fit_max_error_m = st.real(1);
  Statement t = db.prepare("SELECT name || ' (' || vertex_count || ' vertices)' FROM templates ORDER BY id");
  while (t.step()) i.template_names.push_back(t.text(0));
  return i;
}

CheckReport check_database(const Connection& db, bool progress) {
  CheckReport r;
  {
    Statement st = db.prepare("PRAGMA integrity_check");
    while (st.step())
      if (st.text(0) != "ok") r.problems.push_back("integrity: " + st.text(0));
  }
  {
    Statement st = db.prepare("PRAGMA foreign_key_check");
    while (st.step())
      r.problems.push_back("foreign key: " + st.text(0) + " row " + std::to_string(st.int64(1)) + " names a missing " + st.text(2));
  }
  CodecCache codecs(db);
  Progress shown("check: decoding fits", static_cast<long>(db.scalar("SELECT count(*) FROM fits")), progress);
  Statement st = db.prepare("SELECT id FROM fits ORDER BY id");
  while (st.step()) {
    shown.tick();
    const std::int64_t id = st.int64(0);
    try {
      const mesh::Points p = load_fit_positions(db, codecs, id);
      if (!p.allFinite()) r.problems.push_back("fit " + std::to_string(id) + ": a decoded coordinate is not finite");
      ++r.fits_decoded;
    } catch (const Error& e) {
      r.problems.push_back(e.what());
    }
  }
  // Models: each loads whole (mean, components, variances, members, feature map) and fits
  // its template.
  r.fits_unmeasured = fits_without_measurements(db);
  for (const ModelSummary& summary : list_models(db)) {
    try {
      const StoredModel m = load_model(db, summary.name);
      const std::string what = "model '" + summary.name + "': ";
      const std::int64_t vertices = db.scalar("SELECT vertex_count FROM templates WHERE id = " + std::to_string(m.template_id));
      if (m.model.vertex_count() != vertices)
        r.problems.push_back(what + "its mean has " + std::to_string(m.model.vertex_count()) + " vertices, its template " +
                             std::to_string(vertices));
      if (m.model.components.rows() != m.model.mean.size() || m.model.variances.size() != m.model.component_count())
        r.problems.push_back(what + "its components and variances do not match its mean");
      if (!m.model.mean.allFinite() || !m.model.components.allFinite() || !m.model.variances.allFinite())
        r.problems.push_back(what + "a value is not finite");
      if (static_cast<std::int64_t>(m.members.size()) != summary.members)
        r.problems.push_back(what + std::to_string(m.members.size()) + " members loaded, " + std::to_string(summary.members) + " listed");
      ++r.models_loaded;
    } catch (const Error& e) {
      r.problems.push_back(e.what());
    }
  }
  return r;
}

}  // namespace bodyspace::store
