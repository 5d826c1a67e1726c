#include "store/merge.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <map>

#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/progress.h"
#include "store/database.h"
#include "store/sqlite.h"

namespace bodyspace::store {
namespace {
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

// Old id in the input -> new id in the merged database, one table's.
using IdMap = std::map<std::int64_t, std::int64_t>;
struct MergedIds {
  IdMap templates, subjects, scans, fits;
};

// An input that cannot be merged into what came before it: Error(database) naming it.
[[noreturn]] void refuse_input(const std::string& src, const std::string& why) {
  throw Error(ErrorKind::database, src + ": " + why);
}

// The columns `table` has in both the input (src) and the result (main), in the result's
// order, as SQLite's schema has them: a migration that adds a column needs nothing here.
std::vector<std::string> columns_in_both(const Connection& db, const std::string& table) {
  Statement st = db.prepare(
      "SELECT m.name FROM pragma_table_info(?1, 'main') AS m "
      "WHERE m.name IN (SELECT s.name FROM pragma_table_info(?1, 'src') AS s) ORDER BY m.cid");
  st.bind(1, table);
  std::vector<std::string> columns;
  while (st.step("reading the columns of " + table)) columns.push_back(st.text(0));
  return columns;
}

// INSERT of the rows of src.`table` whose `key` is the last parameter into main.`table`:
// every column as it is, but `id` (the copy is numbered where it lands) and the `remapped`
// ones, which take the parameters ?1, ?2, ... in their order (ids this merge renumbered).
std::string row_copy_sql(const Connection& db, const std::string& table, const std::vector<std::string>& remapped,
                         const std::string& key) {
  std::string names, values;
  for (const std::string& c : columns_in_both(db, table)) {
    if (c == "id") continue;
    const auto at = std::find(remapped.begin(), remapped.end(), c);
    names += (names.empty() ? "" : ", ") + sql_identifier(c);
    values += (values.empty() ? "" : ", ") +
              (at == remapped.end() ? sql_identifier(c) : "?" + std::to_string(at - remapped.begin() + 1));
  }
  return "INSERT INTO main." + sql_identifier(table) + " (" + names + ") SELECT " + values + " FROM src." +
         sql_identifier(table) + " WHERE " + sql_identifier(key) + " = ?" + std::to_string(remapped.size() + 1);
}

// One table's row copy (row_copy_sql), compiled once for all of an input's rows.
class RowCopy {
 public:
  RowCopy(const Connection& db, const std::string& table, const std::vector<std::string>& remapped,
          const std::string& key)
      : statement_(db.prepare(row_copy_sql(db, table, remapped, key))) {}
  // The statement for the next row, with no parameters bound yet.
  Statement& next() {
    statement_.reset();
    return statement_;
  }

 private:
  Statement statement_;
};

// A template of the input's row `st` (id, name, connectivity_hash, rest_positions) that an
// earlier input brought under the same name: the input's fits then use that one, which must
// be the same template. False when there is none.
bool reuse_template(Connection& db, const Statement& st, const std::string& src, IdMap& templates) {
  Statement mine = db.prepare("SELECT id, connectivity_hash, rest_positions = ? FROM main.templates WHERE name = ?");
  mine.bind_blob(1, st.blob(3)).bind(2, st.text(1));
  if (!mine.step()) return false;
  if (mine.text(1) != st.text(2) || mine.int64(2) != 1)
    refuse_input(src, "template '" + st.text(1) +
                          "' differs from the one of that name in an earlier input (other triangles or rest shape)");
  templates[st.int64(0)] = mine.int64(0);
  // A rig the earlier input's template lacked (made before rigs were stored) comes from this one.
  Statement rig = db.prepare(
      "UPDATE main.templates SET rig = (SELECT rig FROM src.templates WHERE id = ?) WHERE id = ? AND rig IS NULL");
  rig.bind(1, st.int64(0)).bind(2, mine.int64(0)).run("copying the rig of template '" + st.text(1) + "'");
  return true;
}

void merge_templates(Connection& db, const std::string& src, IdMap& templates) {
  RowCopy copy(db, "templates", {}, "id");
  Statement st = db.prepare("SELECT id, name, connectivity_hash, rest_positions FROM src.templates ORDER BY id");
  while (st.step()) {
    if (reuse_template(db, st, src, templates)) continue;
    copy.next().bind(1, st.int64(0)).run("copying template '" + st.text(1) + "'");
    templates[st.int64(0)] = db.last_insert_id();
  }
}

// A subject of the input's row `st` (id, external_id, sex, age_years, height_m, weight_kg)
// that an earlier input brought: one person in two shards, with the same demographics, or the
// inputs disagree. False when there is none.
bool reuse_subject(Connection& db, const Statement& st, const std::string& src, IdMap& subjects) {
  Statement mine =
      db.prepare("SELECT id, sex, age_years, height_m, weight_kg FROM main.subjects WHERE external_id = ?");
  mine.bind(1, st.text(1));
  if (!mine.step()) return false;
  if (mine.text(1) != st.text(2) || mine.real(2) != st.real(3) || mine.real(3) != st.real(4) ||
      mine.real(4) != st.real(5))
    refuse_input(src, "subject '" + st.text(1) +
                          "' is also in an earlier input with other demographics (sex, age, height or weight)");
  subjects[st.int64(0)] = mine.int64(0);
  return true;
}

void merge_subjects(Connection& db, const std::string& src, IdMap& subjects, MergeSummary& summary) {
  RowCopy copy(db, "subjects", {}, "id");
  Statement st =
      db.prepare("SELECT id, external_id, sex, age_years, height_m, weight_kg FROM src.subjects ORDER BY id");
  while (st.step()) {
    if (reuse_subject(db, st, src, subjects)) {
      ++summary.shared_subjects;
      continue;
    }
    copy.next().bind(1, st.int64(0)).run("copying subject '" + st.text(1) + "'");
    subjects[st.int64(0)] = db.last_insert_id();
  }
}

void copy_scans(Connection& db, MergedIds& ids) {
  RowCopy copy(db, "scans", {"subject_id"}, "id");
  Statement st = db.prepare("SELECT id, subject_id FROM src.scans ORDER BY id");
  while (st.step()) {
    copy.next()
        .bind(1, ids.subjects.at(st.int64(1)))
        .bind(2, st.int64(0))
        .run("copying scan " + std::to_string(st.int64(0)));
    ids.scans[st.int64(0)] = db.last_insert_id();
  }
}

// Every fit, with its pose and its measurements (rows keyed by the fit).
void copy_fits(Connection& db, MergedIds& ids) {
  RowCopy copy(db, "fits", {"subject_id", "template_id", "scan_id"}, "id");
  RowCopy pose(db, "fit_poses", {"fit_id"}, "fit_id");
  RowCopy joints(db, "fit_joint_rotations", {"fit_id"}, "fit_id");
  RowCopy measured(db, "fit_measurements", {"fit_id"}, "fit_id");
  Statement st = db.prepare("SELECT id, subject_id, template_id, scan_id FROM src.fits ORDER BY id");
  while (st.step()) {
    const std::int64_t old_id = st.int64(0);
    Statement& ins = copy.next();
    ins.bind(1, ids.subjects.at(st.int64(1))).bind(2, ids.templates.at(st.int64(2)));
    if (st.is_null(3))
      ins.bind_null(3);
    else
      ins.bind(3, ids.scans.at(st.int64(3)));
    ins.bind(4, old_id).run("copying fit " + std::to_string(old_id));
    const std::int64_t new_id = ids.fits[old_id] = db.last_insert_id();
    pose.next().bind(1, new_id).bind(2, old_id).run("copying the pose of fit " + std::to_string(old_id));
    joints.next().bind(1, new_id).bind(2, old_id).run("copying the pose of fit " + std::to_string(old_id));
    measured.next().bind(1, new_id).bind(2, old_id).run("copying the measurements of fit " + std::to_string(old_id));
  }
}

// Landmark sets: one name, one set (a clash with other contents is refused).
void merge_landmark_sets(Connection& db, const std::string& src, const IdMap& templates) {
  RowCopy copy(db, "landmark_sets", {"template_id"}, "name");
  Statement st = db.prepare("SELECT name, template_id, landmarks FROM src.landmark_sets ORDER BY name");
  while (st.step()) {
    Statement mine = db.prepare("SELECT landmarks = ? FROM main.landmark_sets WHERE name = ?");
    mine.bind(1, st.text(2)).bind(2, st.text(0));
    if (mine.step()) {
      if (mine.int64(0) != 1)
        refuse_input(src, "landmark set '" + st.text(0) + "' differs from the one of that name in an earlier input");
      continue;
    }
    copy.next().bind(1, templates.at(st.int64(1))).bind(2, st.text(0)).run("copying landmark set '" + st.text(0) + "'");
  }
}

// The fit ids of a model's members (JSON) as this merge renumbered them.
std::string renumbered_members(const std::string& members_json, const IdMap& fits, const std::string& src,
                               const std::string& model) {
  nlohmann::json members = nlohmann::json::array();
  try {
    for (const auto& m : nlohmann::json::parse(members_json)) members.push_back(fits.at(m.get<std::int64_t>()));
  } catch (const std::exception&) {
    refuse_input(src, "model '" + model + "' lists members that are not fits of this database");
  }
  return members.dump();
}

void copy_models(Connection& db, const std::string& src, const MergedIds& ids) {
  RowCopy copy(db, "models", {"template_id", "members"}, "id");
  Statement st = db.prepare("SELECT id, name, template_id, members FROM src.models ORDER BY id");
  while (st.step()) {
    Statement clash = db.prepare("SELECT 1 FROM main.models WHERE name = ?");
    clash.bind(1, st.text(1));
    if (clash.step())
      refuse_input(src, "model '" + st.text(1) + "' clashes with a model of that name in an earlier input");
    const std::string members = renumbered_members(st.text(3), ids.fits, src, st.text(1));
    copy.next()
        .bind(1, ids.templates.at(st.int64(2)))
        .bind(2, members)
        .bind(3, st.int64(0))
        .run("copying model '" + st.text(1) + "'");
  }
}

// One input, attached as src, into the result (main), in the order its rows refer to each other.
void merge_one(Connection& db, const std::filesystem::path& in, MergeSummary& summary) {
  const std::string src = in.string();
  MergedIds ids;
  merge_templates(db, src, ids.templates);
  merge_subjects(db, src, ids.subjects, summary);
  copy_scans(db, ids);
  copy_fits(db, ids);
  merge_landmark_sets(db, src, ids.templates);
  copy_models(db, src, ids);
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
      db.exec("ATTACH DATABASE " + sql_string(file_uri(in)) + " AS src", "attaching " + in.string());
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
