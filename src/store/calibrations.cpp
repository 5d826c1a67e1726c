#include "store/calibrations.h"

namespace bodyspace::store {

std::int64_t save_calibration(Connection& db, const CalibrationRecord& r) {
  Transaction tx(db);
  Statement head = db.prepare("INSERT INTO calibrations (reference_path, reference_hash, people, held_out, report) VALUES (?, ?, ?, ?, ?)");
  head.bind(1, r.reference_path).bind(2, r.reference_hash).bind(3, r.people).bind(4, r.held_out).bind(5, r.report);
  head.run("storing the calibration");
  const std::int64_t id = db.last_insert_id();
  db.exec("DELETE FROM measurement_calibrations", "replacing the calibration in force");
  Statement row = db.prepare("INSERT INTO measurement_calibrations (measurement, calibration_id, bias_m, ci95_half_m, sd_m, people) VALUES (?, ?, ?, ?, ?, ?)");
  for (const MeasurementBias& b : r.biases) {
    row.bind(1, b.column).bind(2, id).bind(3, b.bias_m).bind(4, b.ci95_half_m).bind(5, b.sd_m).bind(6, b.people);
    row.run("storing the calibration of " + b.column);
    row.reset();
  }
  tx.commit();
  return id;
}

std::optional<CalibrationRecord> load_calibration(const Connection& db) {
  Statement st = db.prepare(
      "SELECT m.measurement, m.bias_m, m.ci95_half_m, m.sd_m, m.people, c.id, c.reference_path, c.reference_hash, c.people, "
      "c.held_out, c.report, c.created_at FROM measurement_calibrations m JOIN calibrations c ON c.id = m.calibration_id "
      "ORDER BY c.id DESC, m.measurement");
  std::optional<CalibrationRecord> out;
  while (st.step("reading the calibration")) {
    if (!out) {
      out.emplace();
      out->id = st.int64(5);
      out->reference_path = st.text(6);
      out->reference_hash = st.text(7);
      out->people = st.int64(8);
      out->held_out = st.int64(9);
      out->report = st.text(10);
      out->created_at = st.text(11);
    }
    out->biases.push_back({st.text(0), st.real(1), st.real(2), st.real(3), st.int64(4)});
  }
  return out;
}

int clear_calibration(Connection& db) {
  db.exec("DELETE FROM measurement_calibrations", "clearing the calibration");
  return db.changes();
}

}  // namespace bodyspace::store
