// Tests of src/core/io/mesh_io.cpp: reading a mesh by its content.
#include "core/io/mesh_io.h"
#include "core/errors.h"
#include "test_support.h"

#include <gtest/gtest.h>

namespace fx {
namespace {

// A PLY file (a quad and a triangle), whatever its name says.
const char* kAsciiQuad =
    "ply\nformat ascii 1.0\ncomment a quad and a triangle\n"
    "element vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
    "property uchar red\n"
    "element face 2\nproperty list uchar int vertex_indices\n"
    "end_header\n"
    "0 0 0 255\n1 0 0 0\n1 1 0 0\n0 1 0 0\n0.5 2 0.25 7\n"
    "4 0 1 2 3\n3 3 2 4\n";

TEST(MeshIo, SniffsPlyMagicWhateverTheExtension) {
  test::TempDir dir;
  test::write_text(dir.file("mislabelled.obj"), kAsciiQuad);
  EXPECT_EQ(read_mesh(dir.file("mislabelled.obj")).triangle_count(), 3);
  test::write_text(dir.file("x.stl"), "solid x\n");
  EXPECT_THROW(read_mesh(dir.file("x.stl")), ParseError);
}

}  // namespace
}  // namespace fx
