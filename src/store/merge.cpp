#include "store/merge.h"

#include <unistd.h>

#include <cstdio>
#include <map>

#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/progress.h"
#include "store/database.h"
#include "store/measurements.h"
#include "store/sqlite.h"

namespace bodyspace::store {
namespace {
std::string sql_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

// A path as a file: URI (RFC 3986 percent-encoding of what would end or confuse the path).
std::string file_uri(const std::filesystem::path& p) {
  std::string u = "file:";
  for (unsigned char c : std::filesystem::absolute(p).string()) {
    if (c == '%' || c == '?' || c == '#' || c < 0x21 || c > 0x7e) {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", c);
      u += buf;
    } else {
      u += static_cast<char>(c);
    }
  }
  return u + "?mode=ro";
}

void merge_one(Connection& db, const std::filesystem::path& in, MergeSummary& summary) {
  const std::string src = in.string();
  auto refuse = [&](const std::string& why) { throw Error(ErrorKind::database, src + ": " + why); };
  std::map<std::int64_t, std::int64_t> templates, subjects, scans, fits;
  {
    Statement st = db.prepare("SELECT id, name, connectivity_hash, rest_positions FROM src.templates ORDER BY id");
    while (st.step()) {
      Statement mine = db.prepare("SELECT id, connectivity_hash, rest_positions = ? FROM main.templates WHERE name = ?");
      mine.bind_blob(1, st.blob(3)).bind(2, st.text(1));
      if (mine.step()) {
        if (mine.text(1) != st.text(2) || mine.int64(2) != 1)
          refuse("template '" + st.text(1) + "' differs from the one of that name in an earlier input (other triangles or rest shape)");
        templates[st.int64(0)] = mine.int64(0);
        // A rig the earlier input's template lacked (made before rigs were stored) comes from this one.
        Statement rig = db.prepare("UPDATE main.templates SET rig = (SELECT rig FROM src.templates WHERE id = ?) WHERE id = ? AND rig IS NULL");
        rig.bind(1, st.int64(0)).bind(2, mine.int64(0)).run("copying the rig of template '" + st.text(1) + "'");
        continue;
      }
      Statement ins = db.prepare(
          "INSERT INTO main.templates (name, vertex_count, triangle_count, connectivity_hash, triangles, rest_positions, uvs, "
          "landmarks, regions, rig, created_at) SELECT name, vertex_count, triangle_count, connectivity_hash, triangles, rest_positions, "
          "uvs, landmarks, regions, rig, created_at FROM src.templates WHERE id = ?");
      ins.bind(1, st.int64(0)).run("copying template '" + st.text(1) + "'");
      templates[st.int64(0)] = db.last_insert_id();
    }
  }
  {
    Statement st = db.prepare("SELECT id, external_id, sex, age_years, height_m, weight_kg FROM src.subjects ORDER BY id");
    while (st.step()) {
      Statement mine = db.prepare("SELECT id, sex, age_years, height_m, weight_kg FROM main.subjects WHERE external_id = ?");
      mine.bind(1, st.text(1));
      if (mine.step()) {
        if (mine.text(1) != st.text(2) || mine.real(2) != st.real(3) || mine.real(3) != st.real(4) || mine.real(4) != st.real(5))
          refuse("subject '" + st.text(1) + "' is also in an earlier input with other demographics (sex, age, height or weight)");
        subjects[st.int64(0)] = mine.int64(0);
        ++summary.shared_subjects;
        continue;
      }
      Statement ins = db.prepare(
          "INSERT INTO main.subjects (external_id, sex, age_years, height_m, weight_kg, ethnicity, attributes, created_at) "
          "SELECT external_id, sex, age_years, height_m, weight_kg, ethnicity, attributes, created_at FROM src.subjects WHERE id = ?");
      ins.bind(1, st.int64(0)).run("copying subject '" + st.text(1) + "'");
      subjects[st.int64(0)] = db.last_insert_id();
    }
  }
  {
    Statement st = db.prepare("SELECT id, subject_id FROM src.scans ORDER BY id");
    while (st.step()) {
      Statement ins = db.prepare(
          "INSERT INTO main.scans (subject_id, source_path, source_hash, source_bytes, vertex_count, triangle_count, markers, mesh, "
          "created_at) SELECT ?, source_path, source_hash, source_bytes, vertex_count, triangle_count, markers, mesh, created_at "
          "FROM src.scans WHERE id = ?");
      ins.bind(1, subjects.at(st.int64(1))).bind(2, st.int64(0)).run("copying scan " + std::to_string(st.int64(0)));
      scans[st.int64(0)] = db.last_insert_id();
    }
  }
  {
    const std::string columns = measurement_column_list(db);
    Statement st = db.prepare("SELECT id, subject_id, template_id, scan_id FROM src.fits ORDER BY id");
    while (st.step()) {
      Statement ins = db.prepare(
          "INSERT INTO main.fits (subject_id, template_id, scan_id, positions, codec, quantization_bits, max_error_m, method, metrics, "
          "created_at) SELECT ?, ?, ?, positions, codec, quantization_bits, max_error_m, method, metrics, created_at FROM src.fits "
          "WHERE id = ?");
      ins.bind(1, subjects.at(st.int64(1))).bind(2, templates.at(st.int64(2)));
      if (st.is_null(3)) ins.bind_null(3);
      else ins.bind(3, scans.at(st.int64(3)));
      ins.bind(4, st.int64(0)).run("copying fit " + std::to_string(st.int64(0)));
      fits[st.int64(0)] = db.last_insert_id();
      // Its pose, with it.
      Statement pose = db.prepare(
          "INSERT INTO main.fit_poses (fit_id, rotation_x, rotation_y, rotation_z, translation_x, translation_y, translation_z, "
          "max_angle_deg, residual_m) SELECT ?, rotation_x, rotation_y, rotation_z, translation_x, translation_y, translation_z, "
          "max_angle_deg, residual_m FROM src.fit_poses WHERE fit_id = ?");
      pose.bind(1, fits[st.int64(0)]).bind(2, st.int64(0)).run("copying the pose of fit " + std::to_string(st.int64(0)));
      Statement joints = db.prepare(
          "INSERT INTO main.fit_joint_rotations (fit_id, joint, x, y, z) SELECT ?, joint, x, y, z FROM src.fit_joint_rotations "
          "WHERE fit_id = ?");
      joints.bind(1, fits[st.int64(0)]).bind(2, st.int64(0)).run("copying the pose of fit " + std::to_string(st.int64(0)));
      // And its measurements.
      Statement measured = db.prepare("INSERT INTO main.fit_measurements (fit_id, " + columns + ", measured_at) SELECT ?, " + columns +
                                      ", measured_at FROM src.fit_measurements WHERE fit_id = ?");
      measured.bind(1, fits[st.int64(0)]).bind(2, st.int64(0)).run("copying the measurements of fit " + std::to_string(st.int64(0)));
    }
  }
  {
    // Landmark sets: one name, one set (a clash with other contents is refused).
    Statement st = db.prepare("SELECT name, template_id, landmarks FROM src.landmark_sets ORDER BY name");
    while (st.step()) {
      Statement mine = db.prepare("SELECT landmarks = ? FROM main.landmark_sets WHERE name = ?");
      mine.bind(1, st.text(2)).bind(2, st.text(0));
      if (mine.step()) {
        if (mine.int64(0) != 1) refuse("landmark set '" + st.text(0) + "' differs from the one of that name in an earlier input");
        continue;
      }
      Statement ins = db.prepare("INSERT INTO main.landmark_sets (name, template_id, landmarks) VALUES (?, ?, ?)");
      ins.bind(1, st.text(0)).bind(2, templates.at(st.int64(1))).bind(3, st.text(2)).run("copying landmark set '" + st.text(0) + "'");
    }
  }
  {
    Statement st = db.prepare("SELECT id, name, template_id, members FROM src.models ORDER BY id");
    while (st.step()) {
      Statement clash = db.prepare("SELECT 1 FROM main.models WHERE name = ?");
      clash.bind(1, st.text(1));
      if (clash.step()) refuse("model '" + st.text(1) + "' clashes with a model of that name in an earlier input");
      nlohmann::json members = nlohmann::json::array();
      try {
        for (const auto& m : nlohmann::json::parse(st.text(3))) members.push_back(fits.at(m.get<std::int64_t>()));
      } catch (const std::exception&) {
        refuse("model '" + st.text(1) + "' lists members that are not fits of this database");
      }
      Statement ins = db.prepare(
          "INSERT INTO main.models (name, template_id, selection, options, members, data, created_at) "
          "SELECT name, ?, selection, options, ?, data, created_at FROM src.models WHERE id = ?");
      ins.bind(1, templates.at(st.int64(2))).bind(2, members.dump()).bind(3, st.int64(0)).run("copying model '" + st.text(1) + "'");
    }
  }
}
}  // namespace

MergeSummary merge_databases(const std::filesystem::path& out, const std::vector<std::filesystem::path>& inputs, bool progress) {
  if (inputs.empty()) throw_usage("db merge needs at least one input");
  if (std::filesystem::exists(out)) throw_usage(out.string() + " exists: db merge writes a new database");
  for (const auto& in : inputs) open_database(in, false);  // each must be a current bodyspace database
  remove_abandoned_temporaries(out, ".merging-");
  std::filesystem::path tmp = out;
  tmp += ".merging-" + std::to_string(::getpid());
  struct Cleanup {
    std::filesystem::path tmp;
    bool keep = false;
    ~Cleanup() {
      if (keep) return;
      std::error_code ec;
      for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::filesystem::remove(tmp.string() + suffix, ec);
    }
  } cleanup{tmp};
  MergeSummary summary;
  {
    // The result is a new file renamed into place at the end, so the inputs can go in one
    // transaction each (SQLite attaches and detaches only outside transactions).
    Connection db = create_database(tmp);
    Progress shown("merge", static_cast<long>(inputs.size()), progress);
    for (const auto& in : inputs) {
      db.exec("ATTACH DATABASE " + sql_quote(file_uri(in)) + " AS src",
              "attaching " + in.string());
      {
        Transaction tx(db);
        merge_one(db, in, summary);
        tx.commit();
      }
      db.exec("DETACH DATABASE src", "detaching " + in.string());
      ++summary.inputs;
      shown.tick();
    }
    summary.templates = db.scalar("SELECT count(*) FROM templates");
    summary.subjects = db.scalar("SELECT count(*) FROM subjects");
    summary.scans = db.scalar("SELECT count(*) FROM scans");
    summary.fits = db.scalar("SELECT count(*) FROM fits");
    summary.models = db.scalar("SELECT count(*) FROM models");
    db.exec("PRAGMA wal_checkpoint(TRUNCATE)", "checkpointing");
  }
  std::filesystem::rename(tmp, out);
  cleanup.keep = true;
  return summary;
}

}  // namespace bodyspace::store
