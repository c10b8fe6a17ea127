// facexfer — named facial landmarks (iBUG 68 + semantic names) as plain data.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace fx {

//! The 9 named points and their iBUG-68 indices (subject's own left/right).
struct SemanticLandmark {
  //! e.g. "nose_tip".
  const char* name;
  //! 0-based iBUG-68 index.
  int ibug;
};
inline constexpr SemanticLandmark kSemanticLandmarks[] = {
    {"right_eye_outer", 36},    {"right_eye_inner", 39},   {"left_eye_inner", 42},
    {"left_eye_outer", 45},     {"nose_tip", 30},          {"subnasale", 33},
    {"right_mouth_corner", 48}, {"left_mouth_corner", 54}, {"chin", 8},
};

//! Canonical name of iBUG point k (0..67): its semantic name when it has one, else "ibug68_NN".
std::string ibug_name(int k);
//! iBUG index of a name (semantic or "ibug68_NN", NN two digits below 68), or nullopt.
std::optional<int> ibug_index(const std::string& name);
//! A name other than the numbered "ibug68_NN" ones: the 9 semantic points, or a name a user
//! gave (what overlays label and summaries average over).
bool is_named_landmark(const std::string& name);

struct Landmark {
  //! ibug_name() or a name a user gave.
  std::string name;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();  //!< in the mesh's own frame and units
  int triangle = -1;                              //!< surface triangle when known
  //! On `triangle`, corners 0, 1, 2.
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
  double confidence = -1;  //!< 0..1 when known, -1 unknown
};

//! A landmark on a surface's outline as one camera saw it (a 2D detector's jaw line): the ray
//! from the camera's centre through its pixel, not a point of the surface — where the outline
//! lies on the surface depends on where the camera stands.
struct OutlinePoint {
  std::string name;  //!< ibug_name()
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  //!< unit
};

struct LandmarkSet {
  std::vector<Landmark> points;
  //! The first point named `name`, or null (valid while `points` is unchanged).
  const Landmark* find(const std::string& name) const;
};

//! Mean confidence over the named points (is_named_landmark) whose confidence is known; over all
//! points with a known confidence when no named one has it; -1 when none has.
double mean_named_confidence(const LandmarkSet& set);

//! Surface points of one mesh (triangle + barycentric) at the same barycentric coordinates on
//! another embedding `V` of the same triangles `F` — e.g. the template's landmarks on the fitted
//! template. Triangle and barycentric are kept (they refer to F); points without a triangle, or
//! with one outside F, are left out. Precondition: F indexes rows of V.
LandmarkSet carry_landmarks(const LandmarkSet& surface_points, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V);

}  // namespace fx
