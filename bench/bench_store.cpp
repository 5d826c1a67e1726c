// The shape database of issue 5: import 1000 pre-fitted bodies (a generated population's
// manifest) and read all of them back into one matrix (bodies x 3n). Prints seconds, the
// file's size and bytes per body. Pass a count to use another number of bodies.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <unistd.h>

#include "body/data_dir.h"
#include "body/population.h"
#include "store/catalogue.h"
#include "store/database.h"
#include "app/import.h"
#include "app/template_record.h"

using namespace bodyspace;

namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

int main(int argc, char** argv) {
  const int count = argc > 1 ? std::atoi(argv[1]) : 1000;
  if (count < 1) {
    std::fprintf(stderr, "usage: bench_store [BODIES (1000)]\n");
    return 2;
  }
  body::MakeHuman model(body::find_makehuman_data());
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("bodyspace-bench-store-" + std::to_string(::getpid()));
  body::PopulationOptions po;
  po.count = count;
  po.seed = 1;
  auto t0 = std::chrono::steady_clock::now();
  body::generate_population(model, po, dir / "pop");
  std::printf("generated %d bodies in %.1f s (not part of the figures below)\n", count, since(t0));

  for (int jobs : {1, 2}) {
    const std::filesystem::path db_path = dir / ("bench-" + std::to_string(jobs) + ".bodydb");
    store::Connection db = store::create_database(db_path);
    app::ImportOptions o;
    o.jobs = jobs;
    o.progress = false;
    t0 = std::chrono::steady_clock::now();
    const app::ImportSummary s = app::import_manifest(db, dir / "pop" / "manifest.csv", app::makehuman_template_record(model), o);
    const double import_s = since(t0);
    db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
    const auto bytes = static_cast<double>(std::filesystem::file_size(db_path));
    const double blob = static_cast<double>(db.scalar("SELECT sum(length(positions)) FROM fits"));
    std::printf("import, %d job(s): %d bodies in %.2f s (%.0f bodies/s); file %.1f MB, %.1f KB a body (codec %.1f KB)%s\n", jobs,
                s.imported, import_s, s.imported / import_s, bytes / 1048576, bytes / 1024 / s.imported, blob / 1024 / s.imported,
                s.failed ? " FAILURES" : "");

    t0 = std::chrono::steady_clock::now();
    store::CodecCache codecs(db);
    const int n = codecs.codec(1).vertex_count();
    std::printf("  (loading the template and building its codec: %.3f s)\n", since(t0));
    // Row-major: each body one contiguous row (a column-major row write would stride over 3n cache lines).
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> all(s.imported, 3 * n);
    all.setZero();  // first touch of the memory: page faults, slow in a VM; reported apart
    std::printf("  (allocating the %.0f MB matrix: %.3f s)\n", static_cast<double>(all.size()) * 8 / 1048576, since(t0));
    const auto t_decode = std::chrono::steady_clock::now();
    store::Statement st = db.prepare("SELECT f.template_id, f.positions FROM bodies b JOIN fits f ON f.id = b.fit_id ORDER BY b.subject_id");
    mesh::Points p;
    Eigen::Index row = 0;
    while (st.step()) {
      codecs.codec(st.int64(0)).decode(st.blob(1), p, "bench");
      all.row(row++) = Eigen::Map<const Eigen::RowVectorXd>(p.data(), 3 * n);
    }
    const double read_s = since(t0), decode_s = since(t_decode);
    {
      // Where the time goes: SQLite handing out the blobs, against decoding them.
      auto t1 = std::chrono::steady_clock::now();
      store::Statement only = db.prepare("SELECT f.template_id, f.positions FROM bodies b JOIN fits f ON f.id = b.fit_id ORDER BY b.subject_id");
      std::size_t total = 0;
      while (only.step()) total += only.blob(1).size();
      t1 = std::chrono::steady_clock::now();
      store::Statement dec = db.prepare("SELECT f.template_id, f.positions FROM bodies b JOIN fits f ON f.id = b.fit_id ORDER BY b.subject_id");
      int k = 0;
      while (dec.step()) codecs.codec(dec.int64(0)).decode(dec.blob(1), p, "bench"), ++k;
      std::printf("  (query + decode, no copy: %.0f bodies/s)\n", k / since(t1));
      std::printf("  (of which SQLite alone: %.2f s for %.1f MB of blobs)\n", since(t1), static_cast<double>(total) / 1048576);
    }
    std::printf("read back into one %ld x %d matrix: %.2f s in all; query + decode + copy %.2f s (%.0f bodies/s)\n",
                static_cast<long>(row), 3 * n, read_s, decode_s, static_cast<double>(row) / decode_s);
  }
  std::filesystem::remove_all(dir);
  return 0;
}
