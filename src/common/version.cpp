#include "common/version.h"

namespace bodyspace {
std::string_view version() { return BODYSPACE_VERSION; }
}  // namespace bodyspace
