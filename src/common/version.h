// The program's version string, fixed at build time from CMakeLists.txt.
#pragma once
#include <string_view>

namespace bodyspace {
std::string_view version();
}
