#include "app/template_record.h"

#include "fit/poor_regions.h"

namespace bodyspace::app {
// The records, statements and codecs this use case reads and writes.
using namespace store;

TemplateRecord makehuman_template_record(body::MakeHuman& model) {
  const body::Template& t = model.body_template();
  TemplateRecord r;
  r.name = kMakeHumanTemplateName;
  r.rest_positions = t.mesh.positions;
  r.triangles = t.mesh.triangles;
  r.uvs = t.mesh.uvs;
  r.landmarks = t.landmarks;
  r.poor_region = fit::default_poor_regions(model);
  return r;
}

}  // namespace bodyspace::app
