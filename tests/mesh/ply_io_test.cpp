#include <catch2/catch.hpp>

#include <cstdlib>
#include <cstring>

#include "common/errors.h"
#include "helpers.h"
#include "mesh/obj_io.h"
#include "mesh/ply_io.h"
#include "mesh/read_limits.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

namespace {

mesh::Mesh full_cube() {
  mesh::Mesh m = test::unit_cube();
  m.normals = m.positions.array() - 0.5;
  m.confidence.resize(8);
  m.colors.resize(8, 3);
  m.uvs.resize(8, 2);
  for (int i = 0; i < 8; ++i) {
    m.confidence(i) = static_cast<float>(i) / 8.0f;
    m.colors.row(i) << static_cast<std::uint8_t>(i * 30), static_cast<std::uint8_t>(255 - i), 7;
    m.uvs.row(i) << i * 0.125, 1.0 - i * 0.125;
  }
  return m;
}

void require_same(const mesh::Mesh& a, const mesh::Mesh& b) {
  REQUIRE(a.vertex_count() == b.vertex_count());
  REQUIRE(a.triangles == b.triangles);
  CHECK((a.positions - b.positions).cwiseAbs().maxCoeff() < 1e-6);
  REQUIRE(b.has_normals());
  CHECK((a.normals - b.normals).cwiseAbs().maxCoeff() < 1e-6);
  REQUIRE(b.has_confidence());
  CHECK((a.confidence - b.confidence).cwiseAbs().maxCoeff() < 1e-6f);
  REQUIRE(b.has_colors());
  CHECK(a.colors == b.colors);
  REQUIRE(b.has_uvs());
  CHECK((a.uvs - b.uvs).cwiseAbs().maxCoeff() < 1e-6);
}

std::string header(const std::string& format, const std::string& vertex_props, int nv, int nf) {
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(nv) + "\n" + vertex_props +
         "element face " + std::to_string(nf) + "\nproperty list uchar int vertex_indices\nend_header\n";
}
const std::string kXyz = "property float x\nproperty float y\nproperty float z\n";

}  // namespace

TEST_CASE("PLY round trip keeps every property in all three encodings", "[mesh][ply]") {
  const mesh::Mesh m = full_cube();
  for (auto format : {mesh::PlyFormat::ascii, mesh::PlyFormat::binary_little_endian, mesh::PlyFormat::binary_big_endian}) {
    for (bool dbl : {false, true}) {
      const std::string bytes = mesh::serialize_ply(m, {format, dbl, ""});
      require_same(m, mesh::parse_ply(bytes, "cube.ply"));
    }
  }
}

TEST_CASE("PLY big and little endian files hold the same numbers", "[mesh][ply]") {
  const mesh::Mesh m = test::unit_cube();
  const auto le = mesh::parse_ply(mesh::serialize_ply(m, {mesh::PlyFormat::binary_little_endian, false, ""}), "le");
  const auto be = mesh::parse_ply(mesh::serialize_ply(m, {mesh::PlyFormat::binary_big_endian, false, ""}), "be");
  CHECK(le.positions == be.positions);
  CHECK(le.triangles == be.triangles);
  CHECK(le.positions == m.positions);
}

TEST_CASE("PLY reader understands scanner property names and polygon faces", "[mesh][ply]") {
  const std::string text =
      "ply\nformat ascii 1.0\ncomment a scanner's file\nobj_info vendor\n"
      "element vertex 5\nproperty double x\nproperty double y\nproperty double z\n"
      "property float confidence\nproperty float red\nproperty float green\nproperty float blue\n"
      "property float u\nproperty float v\nproperty uchar flags\n"
      "element face 2\nproperty uchar flags\nproperty list uchar uint vertex_index\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\nproperty list uchar int extra\n"
      "end_header\n"
      "0 0 0 0.5 1 0 0 0.1 0.2 9\n1 0 0 0.5 0 1 0 0.1 0.2 9\n1 1 0 0.5 0 0 1 0.1 0.2 9\n"
      "0 1 0 0.5 0.5 0.5 0.5 0.1 0.2 9\n+0.5 0.5 1 1 1 1 1 0.3 0.4 9\n"
      "1 4 0 1 2 3\n0 3 0 1 4\n"
      "0 1 2 7 7\n";
  const mesh::Mesh m = mesh::parse_ply(text, "scan.ply");
  REQUIRE(m.vertex_count() == 5);
  CHECK(m.positions(4, 0) == 0.5);
  REQUIRE(m.triangle_count() == 3);  // the quad became two triangles
  CHECK(m.triangles.row(0) == Eigen::RowVector3i(0, 1, 2));
  CHECK(m.triangles.row(1) == Eigen::RowVector3i(0, 2, 3));
  CHECK(m.triangles.row(2) == Eigen::RowVector3i(0, 1, 4));
  REQUIRE(m.has_confidence());
  CHECK(m.confidence(0) == 0.5f);
  REQUIRE(m.has_colors());
  CHECK(int(m.colors(0, 0)) == 255);
  CHECK(int(m.colors(3, 1)) == 128);
  REQUIRE(m.has_uvs());
  CHECK(m.uvs(4, 1) == Approx(0.4));
}

TEST_CASE("PLY reader takes the `quality` confidence and `s t` texture names", "[mesh][ply]") {
  const std::string text = header("ascii", kXyz + "property float quality\nproperty float s\nproperty float t\n", 3, 1) +
                           "0 0 0 0.25 0 0\n1 0 0 0.5 1 0\n0 1 0 1 0 1\n3 0 1 2\n";
  const mesh::Mesh m = mesh::parse_ply(text, "q.ply");
  CHECK(m.confidence(1) == 0.5f);
  CHECK(m.uvs(2, 1) == 1.0);
}

TEST_CASE("PLY errors name the file and the place at fault", "[mesh][ply][errors]") {
  const mesh::Mesh cube = test::unit_cube();
  const std::string binary = mesh::serialize_ply(cube, {mesh::PlyFormat::binary_little_endian, false, ""});

  SECTION("truncated binary data names the element") {
    const std::string cut = binary.substr(0, binary.size() - 20);
    CHECK_THROWS_WITH(mesh::parse_ply(cut, "cut.ply"), Contains("cut.ply") && Contains("face 10") && Contains("ends early"));
    const size_t body = binary.find("end_header\n") + 11;
    // Too short for its vertices: refused at the header, before anything is read.
    CHECK_THROWS_WITH(mesh::parse_ply(binary.substr(0, body + 40), "cut.ply"),
                      Contains("cut.ply:4") && Contains("8 items of at least 12 bytes but only 40 bytes"));
  }
  SECTION("a count larger than the file") {
    std::string big = binary;
    big.replace(big.find("element vertex 8"), 16, "element vertex 800000000");
    CHECK_THROWS_WITH(mesh::parse_ply(big, "big.ply"), Contains("big.ply:4") && Contains("800000000"));
    std::string huge = binary;
    huge.replace(huge.find("element face 12"), 15, "element face 99999999999999999999");
    CHECK_THROWS_WITH(mesh::parse_ply(huge, "huge.ply"), Contains("huge.ply") && Contains("count"));
  }
  SECTION("an index out of range names the face") {
    const std::string text = header("ascii", kXyz, 3, 2) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 3\n";
    CHECK_THROWS_WITH(mesh::parse_ply(text, "idx.ply"), Contains("idx.ply:14") && Contains("face 1") && Contains("vertex index 3"));
    const std::string negative = header("ascii", kXyz, 3, 1) + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n";
    CHECK_THROWS_WITH(mesh::parse_ply(negative, "neg.ply"), Contains("out of range"));
  }
  SECTION("NaN and infinite coordinates") {
    const std::string nan_text = header("ascii", kXyz, 3, 1) + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n";
    CHECK_THROWS_WITH(mesh::parse_ply(nan_text, "nan.ply"), Contains("nan.ply:11") && Contains("vertex 1") && Contains("not finite"));
    const std::string inf_text = header("ascii", kXyz, 3, 1) + "0 0 0\n1 0 0\n0 inf 0\n3 0 1 2\n";
    CHECK_THROWS_WITH(mesh::parse_ply(inf_text, "inf.ply"), Contains("vertex 2") && Contains("not finite"));
    std::string bin = binary;
    const size_t body = bin.find("end_header\n") + 11;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(&bin[body + 12 * 5 + 4], &nan, 4);
    CHECK_THROWS_WITH(mesh::parse_ply(bin, "nanbin.ply"), Contains("vertex 5") && Contains("'y'"));
  }
  SECTION("unknown property types and malformed headers") {
    const std::string t = header("ascii", kXyz + "property float128 w\n", 1, 0) + "0 0 0 0\n";
    CHECK_THROWS_WITH(mesh::parse_ply(t, "type.ply"), Contains("type.ply:7") && Contains("unknown PLY property type 'float128'"));
    CHECK_THROWS_WITH(mesh::parse_ply("ply\nformat ascii 1.0\nelement vertex 1\n", "noend.ply"), Contains("end_header"));
    CHECK_THROWS_WITH(mesh::parse_ply("OFF\n3 1 0\n", "off.ply"), Contains("not a PLY file"));
    CHECK_THROWS_WITH(mesh::parse_ply("ply\nformat binary_middle_endian 1.0\nend_header\n", "fmt.ply"), Contains("fmt.ply:2"));
    CHECK_THROWS_WITH(mesh::parse_ply(header("ascii", "property float x\nproperty float y\n", 1, 0) + "0 0\n", "xy.ply"),
                      Contains("lacks one of the properties x, y, z"));
    CHECK_THROWS_WITH(mesh::parse_ply("ply\nformat ascii 1.0\nelement vertex -3\nend_header\n", "negcount.ply"),
                      Contains("negcount.ply:3"));
  }
  SECTION("bad data tokens and degenerate faces") {
    const std::string word = header("ascii", kXyz, 3, 1) + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n";
    CHECK_THROWS_WITH(mesh::parse_ply(word, "word.ply"), Contains("word.ply:11") && Contains("'zero'"));
    const std::string two = header("ascii", kXyz, 3, 1) + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n";
    CHECK_THROWS_WITH(mesh::parse_ply(two, "two.ply"), Contains("face 0") && Contains("at least 3"));
  }
  SECTION("an element without properties holds nothing, whatever its count") {
    // Found by fuzzing: such an element once meant a loop of 2^64 - 1 empty reads.
    const std::string text = "ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 18446744073709551615\nelement junk 18446744073709551615\nend_header\n";
    CHECK(mesh::parse_ply(text, "empty.ply").vertex_count() == 0);
    const std::string none = "ply\nformat ascii 1.0\nelement vertex 5\nend_header\n0 0 0\n";
    CHECK_THROWS_WITH(mesh::parse_ply(none, "none.ply"), Contains("lacks one of the properties x, y, z"));
  }
  SECTION("a missing file") {
    CHECK_THROWS_WITH(mesh::read_ply("/nonexistent/scan.ply"), Contains("/nonexistent/scan.ply") && Contains("cannot open"));
  }
}

TEST_CASE("PLY errors are bodyspace input errors", "[mesh][ply][errors]") {
  try {
    mesh::parse_ply("nonsense", "x.ply");
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::input);
  }
}

TEST_CASE("write_ply writes atomically and leaves no temporary", "[mesh][ply]") {
  test::TempDir dir;
  mesh::write_ply(test::unit_cube(), dir / "cube.ply");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    ++files;
    CHECK(e.path().filename() == "cube.ply");
  }
  CHECK(files == 1);
  CHECK(mesh::read_ply(dir / "cube.ply").triangle_count() == 12);
  CHECK_THROWS_WITH(mesh::write_ply(test::unit_cube(), dir / "missing-folder" / "x.ply"), Contains("cannot write"));
}

TEST_CASE("mesh readers check counts against the file's bytes and the limits before allocating", "[mesh][ply][obj][errors][limits]") {
  const mesh::Mesh cube = test::unit_cube();
  const std::string binary = mesh::serialize_ply(cube, {mesh::PlyFormat::binary_little_endian, false, ""});
  // A 2 GB claim (178956971 vertices of 12 bytes) in a file of a few hundred bytes.
  std::string claim = binary;
  claim.replace(claim.find("element vertex 8"), 16, "element vertex 178956971");
  REQUIRE(claim.size() < 1024);
  CHECK_THROWS_WITH(mesh::parse_ply(claim, "claim.ply"),
                    Contains("claim.ply:4") && Contains("178956971 items of at least 12 bytes") && Contains("bytes follow the header"));
  // More vertices than the data holds at 12 bytes each, though at 1 byte each it would.
  std::string more = binary;
  more.replace(more.find("element vertex 8"), 16, "element vertex 30");
  CHECK_THROWS_WITH(mesh::parse_ply(more, "more.ply"), Contains("more.ply:4") && Contains("30 items of at least 12 bytes"));

  const std::string obj = mesh::serialize_obj(cube);
  const mesh::ReadLimits defaults = mesh::read_limits();
  mesh::set_read_limits({5, defaults.triangles});
  CHECK_THROWS_WITH(mesh::parse_ply(binary, "cube.ply"),
                    Contains("cube.ply:4") && Contains("8 vertices, more than bodyspace reads (5; raise BODYSPACE_MAX_VERTICES"));
  CHECK_THROWS_WITH(mesh::parse_obj(obj, "cube.obj"), Contains("cube.obj:") && Contains("more than bodyspace reads (5;"));
  mesh::set_read_limits({defaults.vertices, 10});
  CHECK_THROWS_WITH(mesh::parse_ply(binary, "cube.ply"), Contains("12 triangles, more than bodyspace reads (10; raise BODYSPACE_MAX_TRIANGLES"));
  CHECK_THROWS_WITH(mesh::parse_obj(obj, "cube.obj"), Contains("11 triangles, more than bodyspace reads (10;"));
  CHECK_THROWS_WITH(mesh::set_read_limits({0, 10}), Contains("positive"));
  mesh::set_read_limits(defaults);
  CHECK(mesh::parse_ply(binary, "cube.ply").triangle_count() == 12);
}
