// `import bodyspace`: the shape database, its models and the measurement set from Python,
// with numpy arrays. A thin layer over the library, as the CLI is: each call is the
// library's (the query engine for SQL and synthesis, the store for models and templates, the
// measurer), and a bodyspace error becomes bodyspace.Error with the same message.
//
// Arrays of bodies are (m, n, 3) float64 and of one body (n, 3), metres, in the template's
// vertex order. An array is filled once (bodies of a result are stacked into one as they are
// decoded) and handed to numpy as it is: numpy keeps the buffer alive through a capsule that
// frees it.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "anthropometry/measurer.h"
#include "common/hash.h"
#include "common/errors.h"
#include "common/file_util.h"
#include "fit/registration.h"
#include "fit/registration_cache.h"
#include "mesh/draco_io.h"
#include "mesh/mesh_file.h"
#include "query/mesh_value.h"
#include "query/parser.h"
#include "query/session.h"
#include "scan/markers.h"
#include "store/catalogue.h"
#include "store/database.h"
#include "store/models.h"

namespace py = pybind11;
using namespace bodyspace;

namespace {

// A buffer of doubles handed to numpy without a copy.
py::array_t<double> owned_array(std::vector<double>&& data, const std::vector<py::ssize_t>& shape) {
  auto* kept = new std::vector<double>(std::move(data));
  py::capsule free_it(kept, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>(shape, kept->data(), free_it);
}

// One body, its buffer handed over as it is (Points are row-major: x y z a vertex).
py::array_t<double> points_array(mesh::Points p) {
  auto* kept = new mesh::Points(std::move(p));
  py::capsule free_it(kept, [](void* q) { delete static_cast<mesh::Points*>(q); });
  return py::array_t<double>({kept->rows(), static_cast<Eigen::Index>(3)}, kept->data(), free_it);
}

// Triangles (or any int rows of 3) as a (t, 3) int32 array.
py::array_t<int> triangles_array(const mesh::Triangles& t) {
  py::array_t<int> out({static_cast<py::ssize_t>(t.rows()), static_cast<py::ssize_t>(3)});
  std::memcpy(out.mutable_data(), t.data(), sizeof(int) * static_cast<std::size_t>(t.size()));
  return out;
}

// Names written into a statement bare (a feature in `name => value`, a model in CREATE MODEL).
const std::string& bare_name(const std::string& name, const std::string& who) {
  static const std::regex identifier("[A-Za-z_][A-Za-z0-9_]*");
  if (!std::regex_match(name, identifier)) throw_usage(who + ": '" + name + "' is not a name");
  return name;
}

// Collects a statement's rows; mesh values become positions (decoded from stored fits by the
// template's codec).
class Rows : public query::ResultSink {
 public:
  explicit Rows(store::CodecCache& codecs) : codecs_(codecs) {}
  std::vector<std::string> columns;
  std::vector<std::vector<py::object>> cells;  // by column
  std::vector<std::vector<mesh::Points>> meshes;  // by column, for mesh columns
  std::vector<bool> is_mesh;

  void begin(const std::vector<std::string>& c) override {
    columns = c;
    cells.assign(c.size(), {});
    meshes.assign(c.size(), {});
    is_mesh.assign(c.size(), false);
  }
  void row(const std::vector<query::Cell>& r) override {
    for (std::size_t i = 0; i < r.size(); ++i) {
      const query::Cell& c = r[i];
      switch (c.type) {
        case query::Cell::null: cells[i].push_back(py::none()); break;
        case query::Cell::integer: cells[i].push_back(py::int_(c.i)); break;
        case query::Cell::real: cells[i].push_back(py::float_(c.r)); break;
        case query::Cell::text: cells[i].push_back(py::str(std::string(c.bytes))); break;
        case query::Cell::blob:
          if (query::is_mesh_value(c.bytes)) {
            is_mesh[i] = true;
            meshes[i].push_back(positions(c.bytes, columns[i]));
            cells[i].push_back(py::none());
          } else {
            cells[i].push_back(py::bytes(std::string(c.bytes)));
          }
          break;
      }
    }
  }
  void end() override {}

 private:
  mesh::Points positions(std::string_view value, const std::string& column) {
    const query::MeshHeader h = query::read_mesh_header(value, "column '" + column + "'");
    const std::string_view payload = query::mesh_payload(value);
    if (h.encoding == query::MeshEncoding::stored_fit) return codecs_.codec(h.template_id).decode(payload, "column '" + column + "'");
    mesh::Points p(h.vertex_count, 3);
    std::memcpy(p.data(), payload.data(), std::min<std::size_t>(payload.size(), 24 * static_cast<std::size_t>(h.vertex_count)));
    return p;
  }
  store::CodecCache& codecs_;
};

// Several bodies of one column as one (m, n, 3) array.
py::array_t<double> stack(const std::vector<mesh::Points>& bodies, const std::string& column) {
  const py::ssize_t n = bodies.empty() ? 0 : bodies.front().rows();
  std::vector<double> data;
  data.reserve(bodies.size() * static_cast<std::size_t>(n) * 3);
  for (const auto& b : bodies) {
    if (b.rows() != n) throw_usage("column '" + column + "' holds bodies of different vertex counts");
    data.insert(data.end(), b.data(), b.data() + b.size());
  }
  return owned_array(std::move(data), {static_cast<py::ssize_t>(bodies.size()), n, 3});
}

// `, name => value, ...` for a table function's named arguments.
std::string named_arguments(const py::kwargs& values, const std::string& who) {
  std::string out;
  for (const auto& [k, v] : values) {
    const std::string name = bare_name(py::str(k), who);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v.cast<double>());
    out += ", " + name + " => " + buf;
  }
  return out;
}

py::dict first(const py::list& rows, const std::string& who) {
  if (rows.empty()) throw_usage(who + " gave no row");
  return rows[0].cast<py::dict>();
}

class Database {
 public:
  explicit Database(const std::string& path)
      : path_(path), session_(path, options()), db_(store::open_database(path, false)), codecs_(db_) {}

  /// Column name -> list of values (a mesh column: an (m, n, 3) array).
  py::dict query(const std::string& sql) {
    Rows rows = run(sql);
    py::dict out;
    for (std::size_t i = 0; i < rows.columns.size(); ++i) {
      if (rows.is_mesh[i]) out[py::str(rows.columns[i])] = stack(rows.meshes[i], rows.columns[i]);
      else out[py::str(rows.columns[i])] = py::cast(rows.cells[i]);
    }
    return out;
  }

  /// (bodies (m, n, 3), records) of the subjects' latest fits, optionally filtered by an SQL
  /// condition on the bodies view's columns.
  py::tuple bodies(const std::string& where) {
    const std::string sql = "SELECT subject, sex, age_years, height_m, weight_kg, bmi, ethnicity, fit_id, mesh FROM bodies" +
                            (where.empty() ? std::string() : " WHERE " + where) + " ORDER BY subject";
    Rows rows = run(sql);
    py::list records;
    const std::size_t m = rows.cells.empty() ? 0 : rows.cells[0].size();
    for (std::size_t r = 0; r < m; ++r) {
      py::dict rec;
      for (std::size_t c = 0; c + 1 < rows.columns.size(); ++c) rec[py::str(rows.columns[c])] = rows.cells[c][r];
      records.append(rec);
    }
    return py::make_tuple(stack(rows.meshes.back(), "mesh"), records);
  }

  py::array_t<double> body(const std::string& subject) {
    Rows rows = run("SELECT mesh FROM bodies WHERE subject = " + query::sql_string(subject));
    if (rows.meshes[0].empty()) throw_usage("no subject '" + subject + "' with a fit in " + path_);
    return points_array(std::move(rows.meshes[0].front()));
  }

  /// A subject's latest scan: where it came from, its markers {name: (x, y, z)}, and its
  /// vertices and triangles (stored in the database, else read from its file when that is
  /// still there and unchanged; else only the record).
  py::dict scan(const std::string& subject) {
    store::Statement st = db_.prepare(
        "SELECT c.id, c.source_path, c.source_hash, c.markers, c.mesh FROM scans c JOIN subjects s ON s.id = c.subject_id "
        "WHERE s.external_id = ? ORDER BY c.id DESC LIMIT 1");
    st.bind(1, subject);
    if (!st.step()) throw_usage("no scan of subject '" + subject + "' in " + path_);
    py::dict out;
    out["scan_id"] = st.int64(0);
    const std::string source = st.text(1), hash = st.text(2);
    out["source_path"] = source;
    py::dict markers;
    for (const auto& m : nlohmann::json::parse(st.text(3)))
      markers[py::str(m.at("name").get<std::string>())] = py::make_tuple(m.at("x").get<double>(), m.at("y").get<double>(), m.at("z").get<double>());
    out["markers"] = markers;
    std::optional<mesh::Mesh> m;
    if (!st.is_null(4)) {
      m = mesh::parse_drc(st.blob(4), "the stored scan of subject '" + subject + "'");
    } else if (std::filesystem::exists(source) && fnv1a64_hex(read_file(source)) == hash) {
      m = mesh::read_mesh(source);
    }
    if (m) {
      out["vertices"] = points_array(std::move(m->positions));
      out["triangles"] = triangles_array(m->triangles);
    }
    return out;
  }

  /// n people from the model, as the query language's synthesize() makes them (features as
  /// keyword arguments: people with those features).
  py::array_t<double> synthesize(const std::string& model, int count, int seed, const py::kwargs& features) {
    Rows rows = run("SELECT mesh FROM synthesize(" + query::sql_string(model) + ", " + std::to_string(count) + ", " + std::to_string(seed) +
                    named_arguments(features, "synthesize()") + ")");
    return stack(rows.meshes[0], "mesh");
  }

  /// A model's arrays: mean (n, 3), components (k, n, 3), variances (k,) in m^2, and its
  /// feature map when it has one.
  py::dict model(const std::string& name) {
    const store::StoredModel m = store::load_model(db_, name);
    const auto n = static_cast<py::ssize_t>(m.model.vertex_count());
    const auto k = static_cast<py::ssize_t>(m.model.component_count());
    py::dict out;
    out["name"] = m.name;
    out["template_id"] = m.template_id;
    out["members"] = m.members;
    out["mean"] = owned_array(std::vector<double>(m.model.mean.data(), m.model.mean.data() + m.model.mean.size()), {n, 3});
    // Column-major 3n x k: each component's 3n numbers are contiguous, as (k, n, 3) wants.
    out["components"] = owned_array(std::vector<double>(m.model.components.data(), m.model.components.data() + m.model.components.size()),
                                    {k, n, 3});
    out["variances"] = owned_array(std::vector<double>(m.model.variances.data(), m.model.variances.data() + m.model.variances.size()), {k});
    if (m.features) {
      out["features"] = m.features->names;
      // weights = map @ [features, 1], k x (f + 1), row-major for numpy.
      const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> map = m.features->map;
      out["feature_map"] = owned_array(std::vector<double>(map.data(), map.data() + map.size()), {map.rows(), map.cols()});
    }
    return out;
  }

  /// The template: rest positions (n, 3), triangles (t, 3), UVs (n, 2) when it has them,
  /// landmarks {name: vertex} and the skeleton's joints and parents.
  py::dict template_(std::int64_t id) {
    const store::TemplateRecord& t = codecs_.template_record(id);
    py::dict out;
    out["name"] = t.name;
    out["positions"] = points_array(t.rest_positions);
    out["triangles"] = triangles_array(t.triangles);
    if (t.uvs.size() > 0) {
      py::array_t<double> uv({static_cast<py::ssize_t>(t.uvs.rows()), static_cast<py::ssize_t>(2)});
      for (Eigen::Index r = 0; r < t.uvs.rows(); ++r) uv.mutable_at(r, 0) = t.uvs(r, 0), uv.mutable_at(r, 1) = t.uvs(r, 1);
      out["uvs"] = uv;
    }
    py::dict landmarks;
    for (const auto& l : t.landmarks) landmarks[py::str(l.name)] = l.vertex;
    out["landmarks"] = landmarks;
    if (t.rig) {
      out["joints"] = t.rig->joints;
      out["parents"] = t.rig->parent;
    }
    return out;
  }

  /// The measurement set on a body (n, 3) of a template of this database: {name: metres}.
  py::dict measure(const py::array_t<double, py::array::c_style | py::array::forcecast>& body, std::int64_t template_id) {
    if (body.ndim() != 2 || body.shape(1) != 3) throw_input("measure(): a body is an (n, 3) array");
    mesh::Points p(body.shape(0), 3);
    std::memcpy(p.data(), body.data(), sizeof(double) * static_cast<std::size_t>(p.size()));
    auto it = measurers_.find(template_id);
    if (it == measurers_.end()) {
      const store::TemplateRecord& t = codecs_.template_record(template_id);
      it = measurers_.emplace(template_id, std::make_unique<anthropometry::Measurer>(anthropometry::makehuman_measurer(t.triangles, t.landmarks))).first;
    }
    const std::vector<double> values = it->second->measure_all(p);
    py::dict out;
    for (std::size_t i = 0; i < values.size(); ++i)
      out[py::str(it->second->definitions()[i].name)] = std::isfinite(values[i]) ? py::object(py::float_(values[i])) : py::object(py::none());
    return out;
  }

  /// The template fitted to a scan (Allen et al.'s registration, as `bodyspace fit`): the scan
  /// as a file or as arrays (vertices (p, 3), triangles (t, 3), optional confidence (p,)), its
  /// markers as a CSV file or {name: (x, y, z)}. The registration is built on the first fit
  /// and kept for the next ones.
  py::dict fit(const py::object& scan, const py::object& triangles, const py::object& markers, const py::object& confidence,
               std::int64_t template_id) {
    mesh::Mesh m;
    if (py::isinstance<py::str>(scan)) {
      m = mesh::read_mesh(scan.cast<std::string>());
    } else {
      const auto v = scan.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
      if (v.ndim() != 2 || v.shape(1) != 3) throw_input("fit(): the scan's vertices are a (p, 3) array");
      if (triangles.is_none()) throw_input("fit(): a scan given as an array needs its triangles (t, 3)");
      const auto t = triangles.cast<py::array_t<int, py::array::c_style | py::array::forcecast>>();
      if (t.ndim() != 2 || t.shape(1) != 3) throw_input("fit(): the scan's triangles are a (t, 3) array");
      m.positions.resize(v.shape(0), 3);
      std::memcpy(m.positions.data(), v.data(), sizeof(double) * static_cast<std::size_t>(m.positions.size()));
      m.triangles.resize(t.shape(0), 3);
      std::memcpy(m.triangles.data(), t.data(), sizeof(int) * static_cast<std::size_t>(m.triangles.size()));
      if (!confidence.is_none()) {
        const auto c = confidence.cast<py::array_t<float, py::array::c_style | py::array::forcecast>>();
        if (c.ndim() != 1 || c.shape(0) != v.shape(0)) throw_input("fit(): confidence is one value a scan vertex");
        m.confidence = Eigen::Map<const Eigen::VectorXf>(c.data(), c.shape(0));
      }
      m.validate("the scan array");
    }
    std::vector<scan::Marker> ms;
    if (py::isinstance<py::str>(markers)) {
      const auto file = markers.cast<std::string>();
      ms = scan::parse_markers(read_file(file), file);
    } else if (!markers.is_none()) {
      for (const auto& [k, v] : markers.cast<py::dict>()) {
        const auto xyz = v.cast<std::vector<double>>();
        if (xyz.size() != 3) throw_input("fit(): marker '" + py::str(k).cast<std::string>() + "' is not (x, y, z)");
        ms.push_back({py::str(k).cast<std::string>(), Eigen::Vector3d(xyz[0], xyz[1], xyz[2])});
      }
    }
    // The process's prepared registration of the template (kept between fits, and shared
    // with the model-based fits: fit/registration_cache.h).
    const store::TemplateRecord& t = codecs_.template_record(template_id);
    fit::FitSummary r = fit::RegistrationCache::process()
                            .acquire({t.rest_positions, t.triangles, t.landmarks, t.poor_region, "the template '" + t.name + "'"}, fit::FitOptions{})
                            ->fit(m, ms);
    py::dict out;
    out["summary"] = py::module_::import("json").attr("loads")(r.to_json().dump());
    out["positions"] = points_array(std::move(r.positions));
    return out;
  }

  /// The model's table functions, as the query language has them: rows of {column: value},
  /// meshes as (n, 3) arrays.
  py::list table(const std::string& call) {
    const py::dict columns = query("SELECT * FROM " + call);
    py::list rows;
    std::vector<std::string> keys;
    for (const auto& item : columns) keys.push_back(item.first.cast<std::string>());
    const auto m = static_cast<py::ssize_t>(keys.empty() ? 0 : py::len(columns[py::str(keys.front())]));
    for (py::ssize_t i = 0; i < m; ++i) {
      py::dict row;
      for (const auto& k : keys) row[py::str(k)] = columns[py::str(k)][py::int_(i)];
      rows.append(row);
    }
    return rows;
  }

  py::list edit(const std::string& model, const std::string& subject, const py::kwargs& changes) {
    return table("edit(" + query::sql_string(model) + ", " + query::sql_string(subject) + named_arguments(changes, "edit()") + ")");
  }
  py::dict fit_markers(const std::string& model, const std::string& markers_csv) {
    return first(table("fit_markers(" + query::sql_string(model) + ", " + query::sql_string(markers_csv) + ")"), "fit_markers()");
  }
  py::dict fit_scan(const std::string& model, const std::string& scan_path, bool refine) {
    return first(table("fit_scan(" + query::sql_string(model) + ", " + query::sql_string(scan_path) + ", refine => " + (refine ? "1" : "0") + ")"), "fit_scan()");
  }
  /// CREATE MODEL name OPTIONS (...) AS SELECT * FROM bodies [WHERE ...]: its summary row.
  py::dict build_model(const std::string& name, const std::string& where, int components, const std::vector<std::string>& features) {
    bare_name(name, "build_model()");
    std::string options = "components = " + std::to_string(components);
    if (!features.empty()) {
      options += ", features = (";
      for (std::size_t i = 0; i < features.size(); ++i) {
        options += (i ? ", " : "") + bare_name(features[i], "build_model()");
      }
      options += ")";
    }
    const py::dict summary = query("CREATE MODEL " + name + " OPTIONS (" + options + ") AS SELECT * FROM bodies" +
                                   (where.empty() ? std::string() : " WHERE " + where));
    py::dict out;
    for (const auto& [k, v] : summary) out[k] = v.cast<py::list>()[0];
    return out;
  }

  const std::string& path() const { return path_; }

 private:
  static query::SessionOptions options() {
    query::SessionOptions o;
    o.max_seconds = 0;  // a script's own statements: no time limit
    return o;
  }
  Rows run(const std::string& sql) {
    Rows rows(codecs_);
    const query::Source source(sql, "<python>");
    session_.run(source, 0, sql.size(), rows);
    return rows;
  }

  std::string path_;
  query::Session session_;
  store::Connection db_;
  store::CodecCache codecs_;
  std::map<std::int64_t, std::unique_ptr<anthropometry::Measurer>> measurers_;
};

}  // namespace

PYBIND11_MODULE(bodyspace, m) {
  m.doc() = "bodyspace: a statistical space of human body shapes (Allen, Curless & Popovic 2003). "
            "Bodies are numpy arrays, (n, 3) metres in the template's vertex order.";
  // bodyspace's errors, with their messages (naming the file, subject, model or column).
  py::register_exception<Error>(m, "Error", PyExc_RuntimeError);

  py::class_<Database>(m, "Database", "A bodyspace database (.bodydb), read-only")
      .def(py::init<const std::string&>(), py::arg("path"))
      .def_property_readonly("path", &Database::path)
      .def("query", &Database::query, py::arg("sql"),
           "Runs one statement of the query language; returns {column: values}, a mesh column as an (m, n, 3) array")
      .def("bodies", &Database::bodies, py::arg("where") = "",
           "The subjects' latest fits as (bodies (m, n, 3), records), ordered by subject; `where` filters on the bodies view's columns")
      .def("body", &Database::body, py::arg("subject"), "One subject's latest fit, (n, 3)")
      .def("scan", &Database::scan, py::arg("subject"),
           "A subject's latest scan: source_path, markers {name: (x, y, z)}, and vertices and triangles when the database or the file still has them")
      .def("synthesize", &Database::synthesize, py::arg("model"), py::arg("count"), py::arg("seed") = 1,
           "count people from the model, (count, n, 3); keyword arguments are features (height_m=1.8): people with them")
      .def("model", &Database::model, py::arg("name"), "A model's mean, components, variances and feature map as arrays")
      .def("template", &Database::template_, py::arg("id") = 1, "The template: positions, triangles, uvs, landmarks, joints")
      .def("fit", &Database::fit, py::arg("scan"), py::arg("triangles") = py::none(), py::arg("markers") = py::none(),
           py::arg("confidence") = py::none(), py::arg("template_id") = 1,
           "The template fitted to a scan (a file, or vertices with triangles), with markers (a CSV file or {name: (x, y, z)}): "
           "{positions (n, 3), summary}")
      .def("edit", &Database::edit, py::arg("model"), py::arg("subject"),
           "The subject's body moved by feature changes (height_m=0.05): rows {subject, mesh, original, weights}")
      .def("fit_markers", &Database::fit_markers, py::arg("model"), py::arg("markers_csv"),
           "The model fitted to markers alone: {mesh, weights, rms_mm, markers}")
      .def("fit_scan", &Database::fit_scan, py::arg("model"), py::arg("scan"), py::arg("refine") = true,
           "The model fitted to a scan without markers: {mesh, weights, search_distance_mm, refined}")
      .def("build_model", &Database::build_model, py::arg("name"), py::arg("where") = "", py::arg("components") = 10,
           py::arg("features") = std::vector<std::string>{}, "CREATE MODEL over the bodies (optionally a WHERE condition): its summary")
      .def("measure", &Database::measure, py::arg("body"), py::arg("template_id") = 1,
           "The measurement set (docs/measurements.md) on an (n, 3) body: {name: metres, None where it cannot be taken}");
  m.def("open", [](const std::string& path) { return std::make_unique<Database>(path); }, py::arg("path"),
        "Opens a bodyspace database read-only");
  m.attr("__version__") = BODYSPACE_PY_VERSION;
}
