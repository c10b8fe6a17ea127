// facexfer — dlib's HOG face detector + 68-point shape predictor on rendered images.
#pragma once

#include "core/config.h"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace fx::detect {

//! Debian libdlib-data's model by default (the FACEXFER_DLIB_MODEL cache variable). It was
//! trained on iBUG 300-W, whose licence excludes commercial use.
inline constexpr const char* kDefaultShapePredictor = config::kDlibShapePredictor;

//! A face found in an image: box (x, y, width, height in pixels), detector confidence (HOG SVM
//! margin; > 0 is a detection at dlib's default threshold) and the 68 iBUG points (x right, y down).
struct FaceDetection2D {
  Eigen::Vector4d box = Eigen::Vector4d::Zero();
  double score = 0;
  Eigen::Matrix<double, 68, 2> points = Eigen::Matrix<double, 68, 2>::Zero();
};

//! Loads the shape predictor once (the slow part: load one model per process, see
//! docs/algorithms.md#measured-reasons-for-the-defaults); detection is thread-safe (one HOG
//! scanner per thread).
class DlibFaceModel {
public:
  //! Throws IoError when the model file is missing or unreadable, InvalidInputError when it is
  //! not a 68-point shape predictor.
  explicit DlibFaceModel(const std::string& shape_predictor_path = kDefaultShapePredictor);
  ~DlibFaceModel();

  //! The most confident face in a 3-channel RGB image (`width` × `height` px, rows top-down,
  //! 3 bytes per pixel), with its 68 points in pixels (pixel centres at .5), or nullopt. Faces
  //! scoring below `min_score` are ignored (negative values accept weaker detections).
  std::optional<FaceDetection2D> detect(const std::uint8_t* rgb, int width, int height, double min_score = 0.0) const;

  //! HOG detection score of the most confident face only (no landmarks; same image layout as
  //! detect), or nullopt below `min_score`: used to rank candidate views.
  std::optional<double> face_score(const std::uint8_t* rgb, int width, int height, double min_score = -0.5) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fx::detect
