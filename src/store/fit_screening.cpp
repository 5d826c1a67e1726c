#include "store/fit_screening.h"

#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "store/catalogue.h"

namespace bodyspace::store {

std::string DamagedFit::description() const { return fit_label(fit_id, subject) + ": " + reason; }

std::vector<DamagedFit> find_damaged_fits(const Connection& db, const std::vector<std::int64_t>& fit_ids) {
  // One statement over the ids bound as a JSON array, read in the order given.
  Statement st = db.prepare(
      "SELECT j.value, f.id, f.template_id, f.codec, f.positions, s.external_id FROM json_each(?) j "
      "LEFT JOIN fits f ON f.id = j.value LEFT JOIN subjects s ON s.id = f.subject_id ORDER BY j.key");
  st.bind(1, nlohmann::json(fit_ids).dump());
  CodecCache codecs(db);
  std::vector<DamagedFit> damaged;
  while (st.step()) {
    if (st.is_null(1)) throw Error(ErrorKind::database, db.path().string() + ": no fit " + std::to_string(st.int64(0)));
    DamagedFit d{st.int64(1), st.text(5), ""};
    if (st.text(3) != "bsd1-template") {
      d.reason = "unknown codec '" + st.text(3) + "'";
    } else {
      d.reason = codecs.codec(st.int64(2)).damage(st.blob(4));
      if (d.reason.empty()) continue;
    }
    damaged.push_back(std::move(d));
  }
  return damaged;
}

std::string describe_damaged_fits(const std::vector<DamagedFit>& damaged, size_t limit) {
  std::string out;
  for (size_t i = 0; i < damaged.size() && i < limit; ++i) out += (i ? "; " : "") + damaged[i].description();
  if (damaged.size() > limit) out += "; and " + std::to_string(damaged.size() - limit) + " more";
  return out;
}

}  // namespace bodyspace::store
