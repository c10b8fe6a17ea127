// Fits the template onto one target with its landmark file through the installed library and
// checks the result: template topology, lying on the target. Exit 0 when it does.
// usage: consumer TEMPLATE_DIR TARGET_MESH TARGET_LANDMARKS
#include "core/config.h"
#include "pipeline/target.h"

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: consumer TEMPLATE_DIR TARGET_MESH TARGET_LANDMARKS\n");
    return 2;
  }
  try {
    const fx::pipeline::FaceTemplate tmpl = fx::pipeline::load_template(argv[1], {.load_expressions = false});
    const fx::pipeline::TargetResult r = fx::pipeline::compute_target(tmpl, {"target", argv[2], argv[3]}, nullptr);
    const double mean_iod = r.fit.mean_distance / r.interocular;
    std::printf("facexfer %s: %lld vertices, mean surface distance %.5f IOD, %d folds\n", fx::config::kVersion,
                static_cast<long long>(r.fit.V.rows()), mean_iod, r.fit.folded_after);
    const bool ok = r.fit.V.rows() == tmpl.neutral.V.rows() && mean_iod < 0.01;
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
