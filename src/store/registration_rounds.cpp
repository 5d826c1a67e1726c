#include "store/registration_rounds.h"

#include <nlohmann/json.hpp>

#include "common/errors.h"

namespace bodyspace::store {

std::vector<RoundRecord> load_rounds(const Connection& db) {
  Statement st = db.prepare(
      "SELECT round, components, models, options, subjects, report, started_at, coalesce(finished_at, '') FROM registration_rounds "
      "ORDER BY round");
  std::vector<RoundRecord> out;
  while (st.step("reading the coregistration rounds")) {
    RoundRecord r;
    r.round = static_cast<int>(st.int64(0));
    r.components = static_cast<int>(st.int64(1));
    const nlohmann::json models = nlohmann::json::parse(st.text(2), nullptr, false);
    if (!models.is_object()) throw Error(ErrorKind::database, "coregistration round " + std::to_string(r.round) + ": its models are not a JSON object");
    for (const auto& [sex, name] : models.items()) {
      if (sex.size() != 1 || !name.is_string())
        throw Error(ErrorKind::database, "coregistration round " + std::to_string(r.round) + ": its models name no sex and model: " + st.text(2));
      r.models[sex[0]] = name.get<std::string>();
    }
    r.options = st.text(3);
    r.subjects = st.int64(4);
    if (!st.is_null(5)) r.report = st.text(5);
    r.started_at = st.text(6);
    r.finished_at = st.text(7);
    out.push_back(std::move(r));
  }
  return out;
}

void insert_round(Connection& db, const RoundRecord& r) {
  nlohmann::json models = nlohmann::json::object();
  for (const auto& [sex, name] : r.models) models[std::string(1, sex)] = name;
  Statement st = db.prepare("INSERT INTO registration_rounds (round, components, models, options, subjects) VALUES (?, ?, ?, ?, ?)");
  st.bind(1, static_cast<std::int64_t>(r.round)).bind(2, static_cast<std::int64_t>(r.components)).bind(3, models.dump());
  st.bind(4, r.options).bind(5, r.subjects);
  st.run("storing coregistration round " + std::to_string(r.round));
}

void finish_round(Connection& db, int round, const std::string& report_json) {
  Statement st = db.prepare(
      "UPDATE registration_rounds SET report = ?, finished_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE round = ?");
  st.bind(1, report_json).bind(2, static_cast<std::int64_t>(round));
  st.run("storing the report of coregistration round " + std::to_string(round));
}

void insert_round_fit(Connection& db, int round, const RoundFit& f) {
  Statement st = db.prepare(
      "INSERT INTO registration_round_fits (fit_id, round, subject_id, previous_fit_id, movement_m, area_distortion, "
      "previous_area_distortion, worst_area_distortion, previous_worst_area_distortion) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
  st.bind(1, f.fit_id).bind(2, static_cast<std::int64_t>(round)).bind(3, f.subject_id);
  if (f.previous_fit_id) st.bind(4, *f.previous_fit_id);
  st.bind(5, f.movement_m).bind(6, f.area_distortion).bind(7, f.previous_area_distortion);
  st.bind(8, f.worst_area_distortion).bind(9, f.previous_worst_area_distortion);
  st.run("recording the coregistration round's fit " + std::to_string(f.fit_id));
}

std::vector<RoundFit> round_fits(const Connection& db, int round) {
  Statement st = db.prepare("SELECT fit_id, subject_id, previous_fit_id, movement_m, area_distortion, previous_area_distortion, worst_area_distortion, "
      "previous_worst_area_distortion FROM registration_round_fits "
      "WHERE round = ? ORDER BY fit_id");
  st.bind(1, static_cast<std::int64_t>(round));
  std::vector<RoundFit> out;
  while (st.step("reading the coregistration round's fits")) {
    RoundFit f{st.int64(0), st.int64(1), std::nullopt, st.real(3), st.real(4), st.real(5), st.real(6), st.real(7)};
    if (!st.is_null(2)) f.previous_fit_id = st.int64(2);
    out.push_back(f);
  }
  return out;
}

}  // namespace bodyspace::store
