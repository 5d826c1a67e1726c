// A scan on disk: DIR/scan.ply (binary, with nx ny nz, quality, red green blue),
// DIR/markers.csv (name,x,y,z) and DIR/meta.json (every parameter, counts, holes).
#pragma once
#include <filesystem>
#include <string>

#include "scan/virtual_scanner.h"

namespace bodyspace::scan {

/// The metadata of a scan as JSON text: options, per-head counts, mesh counts, holes.
std::string scan_meta_json(const Scan& scan, const ScanOptions& options, const std::string& body_source,
                           const std::string& texture_source);

/// Writes the three files into `dir` (created if needed), each atomically; meta.json last.
void write_scan(const Scan& scan, const ScanOptions& options, const std::filesystem::path& dir,
                const std::string& body_source, const std::string& texture_source);

}  // namespace bodyspace::scan
