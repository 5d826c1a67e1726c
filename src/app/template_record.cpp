#include "app/template_record.h"

#include "body/population.h"
#include "fit/poor_regions.h"
#include "match/body_rig.h"
#include "transfer/joint_regressor.h"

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
  r.rig = match::make_rig(model.skeleton(), model.skin_weights(), transfer::default_joint_regressor(), t.vertex_count());
  body::set_shape_basis(*r.rig, body::shape_directions(model));
  return r;
}

}  // namespace bodyspace::app
