// The MakeHuman template as the database stores it: rest shape, triangles, UVs, the
// project's landmarks, the regions that scan poorly, and the articulated rig (skeleton's major
// joints, the joint regressor's centres, the skin weights).
#pragma once
#include "body/makehuman.h"
#include "store/catalogue.h"

namespace bodyspace::app {

/// Name under which the MakeHuman base mesh's body is stored.
inline constexpr const char* kMakeHumanTemplateName = "makehuman-base";

store::TemplateRecord makehuman_template_record(body::MakeHuman& model);

}  // namespace bodyspace::app
