#include "store/landmark_sets.h"

#include <nlohmann/json.hpp>

#include "common/errors.h"

namespace bodyspace::store {

void save_landmark_set(Connection& db, const std::string& name, std::int64_t template_id, const std::vector<body::Landmark>& set) {
  if (set.empty()) throw_usage("landmark set '" + name + "' is empty");
  const std::int64_t n = [&] {
    Statement st = db.prepare("SELECT vertex_count FROM templates WHERE id = ?");
    st.bind(1, template_id);
    if (!st.step()) throw_usage("no template " + std::to_string(template_id));
    return st.int64(0);
  }();
  nlohmann::json j = nlohmann::json::array();
  for (const auto& l : set) {
    if (l.vertex < 0 || l.vertex >= n)
      throw_usage("landmark '" + l.name + "' names vertex " + std::to_string(l.vertex) + "; the template has " + std::to_string(n));
    j.push_back({{"name", l.name}, {"vertex", l.vertex}, {"description", l.description}});
  }
  Statement st = db.prepare("INSERT OR REPLACE INTO landmark_sets (name, template_id, landmarks) VALUES (?, ?, ?)");
  st.bind(1, name).bind(2, template_id).bind(3, j.dump());
  st.run("storing landmark set '" + name + "'");
}

std::optional<std::vector<body::Landmark>> load_landmark_set(const Connection& db, const std::string& name) {
  Statement st = db.prepare("SELECT landmarks FROM landmark_sets WHERE name = ?");
  st.bind(1, name);
  if (!st.step()) return std::nullopt;
  std::vector<body::Landmark> out;
  try {
    for (const auto& l : nlohmann::json::parse(st.text(0))) out.push_back({l.at("name"), l.at("vertex"), l.value("description", "")});
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorKind::database, db.path().string() + ": landmark set '" + name + "' is malformed: " + e.what());
  }
  return out;
}

std::vector<std::pair<std::string, int>> list_landmark_sets(const Connection& db) {
  Statement st = db.prepare("SELECT name, json_array_length(landmarks) FROM landmark_sets ORDER BY name");
  std::vector<std::pair<std::string, int>> out;
  while (st.step()) out.emplace_back(st.text(0), static_cast<int>(st.int64(1)));
  return out;
}

}  // namespace bodyspace::store
