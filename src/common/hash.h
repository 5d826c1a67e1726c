// FNV-1a 64: a content's identity (a scan file's, a template's), not security.
#pragma once
#include <string>
#include <string_view>

namespace bodyspace {

/// FNV-1a 64 of bytes, as 16 hex digits.
std::string fnv1a64_hex(std::string_view bytes);

}  // namespace bodyspace
