#include <catch2/catch.hpp>

#include "../../fuzz/grid_codec.h"
#include "body/population.h"
#include "common/errors.h"
#include "common/file_util.h"
#include "helpers.h"
#include "mesh/draco_io.h"
#include "store/body_codec.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

namespace {
mesh::Points a_body(std::uint64_t seed) {
  body::PopulationOptions po;
  po.seed = seed;
  body::Person p = body::draw_person(po, 0);
  return body::realise_person(test::makehuman(), p);
}
}  // namespace

TEST_CASE("a body goes through the codec within its recorded error, in the same vertex order", "[store][codec][data]") {
  const auto& t = test::makehuman().body_template();
  const store::BodyCodec codec(t.mesh.positions, t.mesh.triangles);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const mesh::Points body = a_body(seed);
    const store::EncodedBody e = codec.encode(body);
    CHECK(e.bytes.size() <= 25 * 1024);  // issue 5's target for a 13380-vertex body
    CHECK(e.max_error_m <= 1e-4);
    CHECK(e.max_error_m > 0);
    const mesh::Points back = codec.decode(e.bytes, "test");
    REQUIRE(back.rows() == body.rows());
    // Every vertex comes back at its own index: the error bound holds vertex by vertex.
    CHECK((back - body).cwiseAbs().maxCoeff() == Approx(e.max_error_m).margin(1e-12));
  }
  // A tighter bound costs bytes and is met.
  store::CodecOptions fine;
  fine.max_error_m = 1e-5;
  const mesh::Points body = a_body(4);
  const store::EncodedBody e = codec.encode(body, fine);
  CHECK((codec.decode(e.bytes, "test") - body).cwiseAbs().maxCoeff() <= 1e-5);
  CHECK(e.bytes.size() > codec.encode(body).bytes.size());
}

TEST_CASE("corrupt or foreign codec blobs are refused, naming the blob", "[store][codec][data]") {
  const auto& t = test::makehuman().body_template();
  const store::BodyCodec codec(t.mesh.positions, t.mesh.triangles);
  const store::EncodedBody e = codec.encode(a_body(5));
  auto refused = [&](std::string bytes) {
    try {
      codec.decode(bytes, "fit 7");
    } catch (const Error& err) {
      CHECK(err.kind() == ErrorKind::database);
      CHECK_THAT(err.what(), Contains("fit 7"));
      return true;
    }
    return false;
  };
  CHECK(refused(""));
  CHECK(refused(e.bytes.substr(0, e.bytes.size() / 2)));
  CHECK(refused("XXXX" + e.bytes.substr(4)));
  const store::BodyCodec small(test::icosphere(2).positions, test::icosphere(2).triangles);
  CHECK_THROWS_AS(small.decode(e.bytes, "fit 7"), Error);
  mesh::Points nan = a_body(6);
  nan(10, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(codec.encode(nan), Error);
}

TEST_CASE("Draco mesh files keep the vertex order and the triangles", "[mesh][draco]") {
  mesh::Mesh m = test::icosphere(3, 0.9);
  m.uvs.resize(m.vertex_count(), 2);
  for (int v = 0; v < m.vertex_count(); ++v) m.uvs.row(v) << 0.5 + 0.4 * m.positions(v, 0), 0.5 + 0.4 * m.positions(v, 1);
  const mesh::Mesh back = mesh::parse_drc(mesh::serialize_drc(m), "test.drc");
  REQUIRE(back.vertex_count() == m.vertex_count());
  CHECK(back.triangles == m.triangles);
  CHECK((back.positions - m.positions).cwiseAbs().maxCoeff() < 2 * 1.8 / (1 << 14));
  CHECK((back.uvs - m.uvs).cwiseAbs().maxCoeff() < 1e-3);
  CHECK_THROWS_AS(mesh::parse_drc("not draco", "x.drc"), Error);
}

TEST_CASE("hostile fit blobs and Draco files found by fuzzing are refused, not obeyed", "[store][codec][mesh][draco]") {
  // The inputs are the fuzz targets' seeds (fuzz/seeds/), on the fuzzers' 12 x 12 grid.
  const std::filesystem::path seeds = std::filesystem::path(BODYSPACE_SOURCE_DIR) / "fuzz" / "seeds";
  const auto& grid = fuzz::grid_codec();
  // A Draco buffer declaring 796,590,224 points: Draco reserved gigabytes for it.
  CHECK_THROWS_WITH(grid.decode(read_file(seeds / "body_codec" / "found_huge_point_count.blob"), "fit 3"),
                    Contains("fit 3") && Contains("declares 796590224 points, the template has 144"));
  // Residuals that overflow int32 on adding the prediction.
  CHECK_THROWS_WITH(grid.decode(read_file(seeds / "body_codec" / "found_residual_overflow.blob"), "fit 4"),
                    Contains("fit 4") && Contains("a residual is out of range"));
  // A .drc whose positions are booleans (Draco's conversion loads any byte as a bool).
  CHECK_THROWS_WITH(mesh::parse_drc(read_file(seeds / "drc" / "found_bool_positions.drc"), "bool.drc"),
                    Contains("bool.drc") && Contains("positions must be 32-bit floats"));
  // The valid seeds still decode.
  CHECK(grid.decode(read_file(seeds / "body_codec" / "grid_8.blob"), "seed").rows() == 144);
}
