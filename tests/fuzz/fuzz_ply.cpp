// libFuzzer target for the PLY parser (ascii and binary): parse or throw fx::Error, nothing else.
#include "core/clean/clean_mesh.h"
#include "core/errors.h"
#include "core/io/ply_io.h"

#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const fx::Mesh m =
        fx::parse_ply(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.ply", {.max_elements = 1 << 20});
    fx::validate(m, "fuzz.ply");
    const fx::Mesh again = fx::parse_ply(fx::format_ply(m), "roundtrip.ply");
    if (again.V.rows() != m.V.rows() || again.F != m.F) __builtin_trap();
    if (m.F.rows() > 0 && m.F.rows() < 5000) (void)fx::clean_mesh(m);
  } catch (const fx::Error&) {
  }
  return 0;
}
