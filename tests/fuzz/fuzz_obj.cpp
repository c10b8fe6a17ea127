// libFuzzer target for the OBJ parser: any input must parse or throw fx::Error — never crash,
// hang, leak or read out of bounds. Build: scripts/fuzz.sh; corpus: tests/fuzz/corpus/obj.
#include "core/clean/clean_mesh.h"
#include "core/errors.h"
#include "core/io/obj_io.h"

#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const fx::Mesh m =
        fx::parse_obj(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.obj", {.max_elements = 1 << 20});
    fx::validate(m, "fuzz.obj");
    const std::string text = fx::format_obj(m);
    const fx::Mesh again = fx::parse_obj(text, "roundtrip.obj");
    if (again.V.rows() != m.V.rows() || again.F != m.F) __builtin_trap();  // round trip broke
    if (m.F.rows() > 0 && m.F.rows() < 5000) (void)fx::clean_mesh(m);
  } catch (const fx::Error&) {
  }
  return 0;
}
