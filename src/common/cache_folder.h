// Where bodyspace keeps what it can make again but need not: work that depends only on its
// inputs (a template's decimation), remembered between runs of the program. Nothing kept
// there is ever needed: a missing, unreadable or damaged entry is made again.
#pragma once
#include <filesystem>

namespace bodyspace {

/// $BODYSPACE_CACHE_DIR; else $XDG_CACHE_HOME/bodyspace; else $HOME/.cache/bodyspace (the XDG
/// base directory rule). Empty (no caching) when BODYSPACE_CACHE_DIR is "off" (any case), or no folder
/// can be named. Not created here.
std::filesystem::path cache_folder();

}  // namespace bodyspace
