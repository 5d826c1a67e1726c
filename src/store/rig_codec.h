// The rig's form in the database (templates.rig): a compact little-endian binary, versioned,
// that decode_rig checks before anything reads it.
#pragma once
#include <string>
#include <string_view>

#include "body/rig.h"

namespace bodyspace::store {

std::string encode_rig(const body::BodyRig& rig);
/// \throw Error(data) naming `what` for a truncated or inconsistent blob.
body::BodyRig decode_rig(std::string_view bytes, const std::string& what);

}  // namespace bodyspace::store
