// facexfer pipeline tests — files made from the ict-dev benchmark cases.
#pragma once

#include "core/io/mesh_io.h"
#include "core/landmarks.h"
#include "test_support.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

namespace fx::test {

//! The case's 68 ground-truth landmarks (its template landmark vertices of gt_neutral.obj) as a
//! facexfer landmark file at `out`; returns `out`.
inline std::string write_ground_truth_landmarks(const std::filesystem::path& case_dir, const std::string& out) {
  const Mesh gt = read_mesh((case_dir / "gt_neutral.obj").string());
  std::ifstream cj(case_dir / "case.json");
  const auto c = nlohmann::json::parse(cj);
  nlohmann::json lm;
  for (int k = 0; k < 68; ++k) {
    const int v = c["landmarks68_template_vertices"][k].get<int>();
    lm["landmarks"][ibug_name(k)] = {gt.V(v, 0), gt.V(v, 1), gt.V(v, 2)};
  }
  write_text(out, lm.dump());
  return out;
}

}  // namespace fx::test
