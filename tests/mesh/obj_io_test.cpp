#include <catch2/catch.hpp>

#include "helpers.h"
#include "mesh/obj_io.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

TEST_CASE("OBJ reader handles every face form, negative indices and n-gons", "[mesh][obj]") {
  const std::string text =
      "# comment\nmtllib x.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1 1.0\n"
      "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
      "g base\nusemtl skin\ns off\nf 1/1 2/2 3/3 4/4\n"
      "g tip\nf 1//1 2//1 5//1\nf -5/-4/1 -2/-1/1 -1\n"
      "g pentagon\nf 1 2 3 5 4\n";
  const mesh::ObjFile obj = mesh::parse_obj(text, "t.obj");
  REQUIRE(obj.mesh.vertex_count() == 5);
  CHECK(obj.mesh.positions(4, 2) == 1.0);
  REQUIRE(obj.mesh.triangle_count() == 2 + 1 + 1 + 3);
  CHECK(obj.mesh.triangles.row(0) == Eigen::RowVector3i(0, 1, 2));
  CHECK(obj.mesh.triangles.row(1) == Eigen::RowVector3i(0, 2, 3));
  CHECK(obj.mesh.triangles.row(3) == Eigen::RowVector3i(0, 3, 4));  // -5, -2, -1
  CHECK(obj.corner_texcoords.row(0) == Eigen::RowVector3i(0, 1, 2));
  CHECK(obj.corner_texcoords(2, 0) == -1);
  REQUIRE(obj.group_names.size() == 3);
  CHECK(obj.triangle_group[2] == obj.find_group("tip"));
  CHECK(obj.triangle_polygon[1] == 0);
  REQUIRE(obj.mesh.has_uvs());
  CHECK(obj.mesh.uvs(2, 0) == 1.0);

  std::vector<int> map;
  const mesh::Mesh tip = mesh::select_group(obj, "tip", &map);
  CHECK(tip.vertex_count() == 4);
  CHECK(map == std::vector<int>{0, 1, 3, 4});
  CHECK(tip.triangles.row(1) == Eigen::RowVector3i(0, 2, 3));
  CHECK_THROWS_WITH(mesh::select_group(obj, "nope"), Contains("no group named 'nope'"));
}

TEST_CASE("OBJ errors name the file and line", "[mesh][obj][errors]") {
  CHECK_THROWS_WITH(mesh::parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "a.obj"),
                    Contains("a.obj:4") && Contains("vertex index 4 is out of range"));
  CHECK_THROWS_WITH(mesh::parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", "zero.obj"), Contains("zero.obj:4"));
  CHECK_THROWS_WITH(mesh::parse_obj("v 0 0 0\nv 1 0 0\nf 1 2\n", "b.obj"), Contains("b.obj:3") && Contains("at least 3"));
  CHECK_THROWS_WITH(mesh::parse_obj("v 0 zero 0\n", "c.obj"), Contains("c.obj:1") && Contains("'zero'"));
  CHECK_THROWS_WITH(mesh::parse_obj("v 0 0\n", "d.obj"), Contains("d.obj:1") && Contains("missing z"));
  CHECK_THROWS_WITH(mesh::parse_obj("v 0 0 0\nv nan 0 0\n", "e.obj"), Contains("e.obj:2") && Contains("not finite"));
  CHECK_THROWS_WITH(mesh::parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/2 2/1 3/1\n", "f.obj"),
                    Contains("f.obj:5") && Contains("texture coordinate index 2"));
  CHECK_THROWS_WITH(mesh::parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", "g.obj"), Contains("malformed vertex index 'x'"));
  CHECK_THROWS_WITH(mesh::read_obj("/nonexistent/base.obj"), Contains("/nonexistent/base.obj"));
}

TEST_CASE("OBJ writer round-trips positions, UVs and triangles", "[mesh][obj]") {
  mesh::Mesh m = test::unit_cube();
  m.uvs = m.positions.leftCols(2);
  const mesh::ObjFile back = mesh::parse_obj(mesh::serialize_obj(m), "rt.obj");
  CHECK(back.mesh.positions == m.positions);
  CHECK(back.mesh.triangles == m.triangles);
  CHECK(back.mesh.uvs == m.uvs);
}

TEST_CASE("OBJ writer keeps seam-exact corner texture coordinates", "[mesh][obj]") {
  mesh::Mesh m = test::unit_cube();
  mesh::Uvs table(3, 2);
  table << 0, 0, 1, 0, 0.5, 1;
  mesh::Triangles corners(m.triangle_count(), 3);
  for (int t = 0; t < m.triangle_count(); ++t) corners.row(t) << 0, 1, 2;
  const mesh::ObjFile back = mesh::parse_obj(mesh::serialize_obj(m, table, corners), "seam.obj");
  CHECK(back.texcoords == table);
  CHECK(back.corner_texcoords == corners);
  CHECK(back.mesh.triangles == m.triangles);
}
