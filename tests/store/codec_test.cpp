#include <catch2/catch.hpp>

#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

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
  // Other tools write edgebreaker connectivity (glTF's Draco meshes): its header's counts are
  // read before Draco sizes its tables.
  draco::Mesh dm;
  dm.set_num_points(static_cast<std::uint32_t>(m.vertex_count()));
  draco::GeometryAttribute ga;
  ga.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, sizeof(float) * 3, 0);
  const int pos = dm.AddAttribute(ga, true, static_cast<std::uint32_t>(m.vertex_count()));
  for (int v = 0; v < m.vertex_count(); ++v) {
    const float p[3] = {static_cast<float>(m.positions(v, 0)), static_cast<float>(m.positions(v, 1)), static_cast<float>(m.positions(v, 2))};
    dm.attribute(pos)->SetAttributeValue(draco::AttributeValueIndex(static_cast<std::uint32_t>(v)), p);
  }
  dm.SetNumFaces(static_cast<std::size_t>(m.triangle_count()));
  for (int f = 0; f < m.triangle_count(); ++f)
    dm.SetFace(draco::FaceIndex(static_cast<std::uint32_t>(f)),
               {draco::PointIndex(static_cast<std::uint32_t>(m.triangles(f, 0))), draco::PointIndex(static_cast<std::uint32_t>(m.triangles(f, 1))),
                draco::PointIndex(static_cast<std::uint32_t>(m.triangles(f, 2)))});
  draco::Encoder encoder;
  encoder.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
  draco::EncoderBuffer buffer;
  REQUIRE(encoder.EncodeMeshToBuffer(dm, &buffer).ok());
  const mesh::Mesh edgebreaker = mesh::parse_drc(std::string(buffer.data(), buffer.size()), "edgebreaker.drc");
  CHECK(edgebreaker.triangle_count() == m.triangle_count());
  CHECK(edgebreaker.vertex_count() == m.vertex_count());
}

TEST_CASE("hostile fit blobs and Draco files found by fuzzing are refused, not obeyed", "[store][codec][mesh][draco]") {
  // The inputs are the fuzz targets' seeds (fuzz/seeds/), on the fuzzers' 12 x 12 grid.
  const std::filesystem::path seeds = std::filesystem::path(BODYSPACE_SOURCE_DIR) / "fuzz" / "seeds";
  const auto& grid = fuzz::grid_codec();
  // A Draco buffer declaring 796,590,224 points: Draco reserved gigabytes for it.
  CHECK_THROWS_WITH(grid.decode(read_file(seeds / "body_codec" / "found_huge_point_count.blob"), "fit 3"),
                    Contains("fit 3") && Contains("declares 796590224 points, the template has 144"));
  // Residuals that overflow int32 on adding the prediction (BSD1; the check is the one both
  // layouts share).
  CHECK_THROWS_WITH(grid.decode(read_file(seeds / "body_codec" / "found_residual_overflow.blob"), "fit 4"),
                    Contains("fit 4") && Contains("a residual is out of range"));
  // A .drc whose positions are booleans (Draco's conversion loads any byte as a bool).
  CHECK_THROWS_WITH(mesh::parse_drc(read_file(seeds / "drc" / "found_bool_positions.drc"), "bool.drc"),
                    Contains("bool.drc") && Contains("positions must be 32-bit floats"));
  // 87 bytes of an old bitstream (1.1) whose edgebreaker header claimed billions of faces:
  // Draco reserved gigabytes for them.
  CHECK_THROWS_WITH(mesh::parse_drc(read_file(seeds / "drc" / "found_huge_face_claim.drc"), "huge.drc"),
                    Contains("huge.drc") && Contains("bitstream version 1.1"));
  // The same claims in today's bitstream (2.2, edgebreaker), refused before Draco reads them:
  // past the read limits, or past what the file's bytes can hold.
  const std::string header("DRACO\x02\x02\x01\x01\x00\x00\x00\x10", 13);
  CHECK_THROWS_WITH(mesh::parse_drc(header + "\xff\xff\xff\x0f" + std::string(64, '@'), "claim.drc"),
                    Contains("claim.drc") && Contains("33554431 triangles, more than bodyspace reads"));
  CHECK_THROWS_WITH(mesh::parse_drc(header + "\xc0\x84\x3d" + std::string(64, '@'), "claim.drc"),
                    Contains("claim.drc") && Contains("claims 1000000 triangles"));
}

TEST_CASE("fits stored in the first layout (BSD1) still decode, and new ones are written in BSD2", "[store][codec]") {
  // The seeds of fuzz/seeds/body_codec/ as make_body_codec_seeds wrote them: bsd1_grid_N by
  // the codec before issue 17, grid_N by today's, from the same bumps.
  const std::filesystem::path seeds = std::filesystem::path(BODYSPACE_SOURCE_DIR) / "fuzz" / "seeds" / "body_codec";
  const auto& grid = fuzz::grid_codec();
  int index = 0;
  for (double amplitude : {0.0, 0.003, 0.05})
    for (double max_error : {1e-4, 1e-3})
      for (int speed : {0, 10}) {
        mesh::Points body = grid.reference();
        for (int i = 0; i < body.rows(); ++i) body(i, 2) = amplitude * std::sin(40 * body(i, 0)) * std::cos(30 * body(i, 1));
        const std::string name = "grid_" + std::to_string(index++) + ".blob";
        const std::string old_bytes = read_file(seeds / ("bsd1_" + name)), new_bytes = read_file(seeds / name);
        CHECK(old_bytes.compare(0, 4, "BSD1") == 0);
        CHECK(new_bytes.compare(0, 4, "BSD2") == 0);
        CHECK(grid.damage(old_bytes).empty());
        CHECK((grid.decode(old_bytes, name) - body).cwiseAbs().maxCoeff() <= max_error);
        CHECK((grid.decode(new_bytes, name) - body).cwiseAbs().maxCoeff() <= max_error);
        // Today's encoder writes what the seed holds: the layout is stable.
        store::CodecOptions options;
        options.max_error_m = max_error;
        options.speed = speed;
        CHECK(grid.encode(body, options).bytes == new_bytes);
      }
}
