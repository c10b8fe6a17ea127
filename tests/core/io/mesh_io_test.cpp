// Tests of src/core/io/mesh_io.cpp: reading a mesh by its content.
#include "core/io/mesh_io.h"
#include "core/errors.h"
#include "test_support.h"

#include <gtest/gtest.h>

namespace fx {
namespace {

TEST(MeshIo, SniffsPlyMagicWhateverTheExtension) {
  test::TempDir dir;
  test::write_text(dir.file("mislabelled.obj"), test::kAsciiPlyQuad);
  EXPECT_EQ(read_mesh(dir.file("mislabelled.obj")).triangle_count(), 3);
  test::write_text(dir.file("x.stl"), "solid x\n");
  EXPECT_THROW(read_mesh(dir.file("x.stl")), ParseError);
}

}  // namespace
}  // namespace fx
