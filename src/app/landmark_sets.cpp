#include "app/landmark_sets.h"

#include "body/landmarks.h"
#include "common/errors.h"
#include "common/file_util.h"
#include "store/catalogue.h"
#include "store/landmark_sets.h"

namespace bodyspace::app {

AddedLandmarkSet add_landmark_set(store::Connection& db, const std::string& name, const std::filesystem::path& file) {
  const std::vector<std::int64_t> templates = store::template_ids(db);
  if (templates.size() != 1)
    throw_usage(db.path().string() + ": landmark sets need a database with one template, it has " + std::to_string(templates.size()));
  const store::TemplateRecord t = store::load_template(db, templates[0]);
  const auto set = body::parse_landmarks(read_file(file), file.string(), static_cast<int>(t.rest_positions.rows()));
  store::save_landmark_set(db, name, t.id, set);
  return {set.size(), t.name};
}

}  // namespace bodyspace::app
