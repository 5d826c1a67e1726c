// The query language on a 1000-body database: a measurement over every stored body
// (decoding each fit), CREATE MODEL, and 10,000 synthesised bodies aggregated as they
// stream (seconds and peak memory), with the plain-SQL cost beside them for scale.
// Usage: bench_query [OUT_DIR]   (default bench-query-out/; the population is made there)
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "body/data_dir.h"
#include "body/population.h"
#include "query/output.h"
#include "query/session.h"
#include "store/database.h"
#include "app/import.h"
#include "app/template_record.h"

using namespace bodyspace;

namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
double peak_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}
// Runs one statement; returns its CSV output (small results only) and prints its time.
std::string run(query::Session& s, const std::string& sql, const char* what) {
  std::ostringstream out;
  auto sink = query::make_sink(query::OutputFormat::csv, out);
  const query::Source src(sql, "<bench>");
  const auto t0 = std::chrono::steady_clock::now();
  s.run(src, 0, sql.size(), *sink);
  const double sec = since(t0);
  std::string result = out.str();
  result = result.substr(result.find('\n') + 1);
  if (!result.empty() && result.back() == '\n') result.pop_back();
  std::printf("%-58s %7.3f s  peak RSS %6.0f MB  -> %s\n", what, sec, peak_mb(), result.c_str());
  return result;
}
}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "bench-query-out";
  std::filesystem::create_directories(out);
  const std::filesystem::path db_path = out / "bench.bodydb";
  if (!std::filesystem::exists(db_path)) {
    body::MakeHuman model(body::find_makehuman_data());
    const auto t0 = std::chrono::steady_clock::now();
    body::PopulationOptions po;
    po.count = 1000;
    po.seed = 1;
    body::generate_population(model, po, out / "population");
    store::Connection db = store::create_database(db_path);
    app::ImportOptions io;
    io.progress = false;
    app::import_manifest(db, out / "population" / "manifest.csv", app::makehuman_template_record(model), io);
    std::printf("setup: 1000 bodies generated and imported in %.1f s (kept for the next run)\n", since(t0));
  }
  query::Session s(db_path);
  std::printf("after opening the database: peak RSS %.0f MB\n", peak_mb());
  run(s, "SELECT count(*), avg(height_m) FROM bodies", "plain SQL: count, avg(height_m) over 1000 bodies");
  run(s, "SELECT avg(stature(mesh)) FROM bodies", "SELECT avg(stature(mesh)) FROM bodies (1000 decoded)");
  run(s, "SELECT avg(stature(mesh)), avg(volume(mesh)) FROM bodies", "stature and volume of each (decoded once a row)");
  run(s, "SELECT avg(circumference(mesh, 'waist')) FROM bodies", "avg waist circumference over 1000 bodies");
  // Made once and kept: a second run shows the synthesis's own peak memory, without the
  // 1000-body matrix of the PCA.
  run(s, "CREATE MODEL IF NOT EXISTS bench OPTIONS (components = 50, features = (height_m, cbrt(weight_kg))) AS SELECT * FROM bodies",
      "CREATE MODEL k = 50 of 1000 bodies (first run only)");
  run(s, "SELECT count(*), avg(stature(mesh)) FROM synthesize('bench', 10000, 1)", "synthesize 10,000 and aggregate stature");
  run(s, "SELECT avg(circumference(mesh, 'waist')) FROM synthesize('bench', 10000, 1)", "synthesize 10,000 and aggregate waist girth");
  run(s, "SELECT avg(stature(mesh)) FROM synthesize('bench', 10000, 2, height_m => 1.7, weight_kg => 65)",
      "synthesize 10,000 at 1.70 m, 65 kg: stature");
  std::printf("peak RSS at the end: %.0f MB (a 10,000-body matrix would be %.0f MB)\n", peak_mb(), 10000.0 * 13380 * 3 * 8 / 1048576);
  return 0;
}
