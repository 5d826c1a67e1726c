// EXPORT (SELECT ...) TO 'folder' [FORMAT ply|obj|drc] [OVERWRITE]: one mesh file a row.
// Files are written into a staging folder inside the target and moved into place only when
// every row has been written, so a failure leaves the folder as it was.
#include <random>
#include <set>

#include "mesh/mesh_file.h"
#include "query/session_impl.h"

namespace bodyspace::query {
namespace {

bool safe_file_name(const std::string& name) {
  if (name.empty() || name.size() > 200 || name[0] == '.') return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) return false;
  return true;
}

// Removes what a failed export made: the staging folder, and the target if it was new.
class Staging {
 public:
  Staging(std::filesystem::path target) : target_(std::move(target)) {
    created_target_ = !std::filesystem::exists(target_);
    std::filesystem::create_directories(target_);
    std::random_device rd;
    dir_ = target_ / (".bodyspace-export-" + std::to_string(rd()));
    std::filesystem::create_directory(dir_);
  }
  ~Staging() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
    if (!done_ && created_target_) std::filesystem::remove_all(target_, ec);
  }
  const std::filesystem::path& dir() const { return dir_; }
  void done() { done_ = true; }

 private:
  std::filesystem::path target_, dir_;
  bool created_target_ = false, done_ = false;
};

// EXPORT, planned (its rows' query is compiled when it runs, and when it is described).
class ExportPlan : public SessionPlan {
 public:
  ExportPlan(Session::Impl& s, const ExportBodies& e, const Source& src, std::size_t at)
      : SessionPlan(s, src, at), e_(e) {}

  std::vector<std::string> describe() const override {
    std::vector<std::string> rows = s_.described_sql("rows of: ", e_.select, src_, at_);
    rows.push_back("write one ." + e_.format + " file a row into " + e_.folder +
                   (e_.overwrite ? ", replacing files of the same names" : ", refusing to overwrite files"));
    return rows;
  }

  void execute(ResultSink& sink) override { s_.export_bodies(e_, src_, at_, sink); }

 private:
  const ExportBodies& e_;
};

}  // namespace

std::unique_ptr<Plan> plan_export(Session::Impl& s, const ExportBodies& e, const Source& src, std::size_t at) {
  return std::make_unique<ExportPlan>(s, e, src, at);
}

void Session::Impl::export_bodies(const ExportBodies& e, const Source& src, std::size_t at, ResultSink& sink) {
  const std::filesystem::path folder = context.resolve(e.folder);
  Stmt st = prepare(e.select, src, at);
  const auto cols = column_names(st.handle());
  auto index_of = [&](const char* name) {
    const auto it = std::find(cols.begin(), cols.end(), name);
    return it == cols.end() ? -1 : static_cast<int>(it - cols.begin());
  };
  const int mesh_col = index_of("mesh");
  if (mesh_col < 0) throw_at(src, e.select.source_begin(), "EXPORT: the query gives no mesh column");
  int name_col = index_of("name");
  if (name_col < 0) name_col = index_of("subject");
  Staging staging(folder);
  std::vector<std::string> files;
  std::set<std::string> seen;
  std::int64_t row = 0;
  while (step(st.handle(), src, at)) {
    ++row;
    std::string name;
    if (name_col >= 0 && sqlite3_column_type(st.handle(), name_col) != SQLITE_NULL) {
      name = reinterpret_cast<const char*>(sqlite3_column_text(st.handle(), name_col));
    } else {
      char buf[32];
      std::snprintf(buf, sizeof buf, "body_%05lld", static_cast<long long>(row));
      name = buf;
    }
    if (!safe_file_name(name))
      throw_at(src, e.select.source_begin(),
               "EXPORT: row " + std::to_string(row) + ": '" + name +
                   "' cannot be a file name (letters, digits, '.', '_' and '-' only, not starting with '.')");
    const std::string file = name + "." + e.format;
    if (!seen.insert(file).second)
      throw_at(src, e.select.source_begin(),
               "EXPORT: row " + std::to_string(row) + ": the name '" + name + "' comes twice");
    if (!e.overwrite && std::filesystem::exists(folder / file))
      throw_at(src, e.folder_at, "EXPORT: " + (folder / file).string() + " exists (add OVERWRITE to replace it)");
    if (sqlite3_column_type(st.handle(), mesh_col) != SQLITE_BLOB)
      throw_at(src, e.select.source_begin(), "EXPORT: row " + std::to_string(row) + " has no mesh");
    const std::string_view v(static_cast<const char*>(sqlite3_column_blob(st.handle(), mesh_col)),
                             static_cast<std::size_t>(sqlite3_column_bytes(st.handle(), mesh_col)));
    MeshHeader h;
    const mesh::Points& p = context.positions(v, "EXPORT: the mesh of row " + std::to_string(row), &h);
    mesh::write_mesh(store::template_mesh(context.template_record(h.template_id), p), staging.dir() / file);
    files.push_back(file);
  }
  st.finalize();  // the read is over: release its lock before anything is written
  for (const auto& f : files)
    if (!e.overwrite && std::filesystem::exists(folder / f))
      throw_at(src, e.folder_at, "EXPORT: " + (folder / f).string() + " exists (add OVERWRITE to replace it)");
  for (const auto& f : files) std::filesystem::rename(staging.dir() / f, folder / f);
  staging.done();
  emit(sink, {"files", "folder", "format"}, {{static_cast<std::int64_t>(files.size()), e.folder, e.format}});
}

}  // namespace bodyspace::query
