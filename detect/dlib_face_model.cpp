#include "detect/dlib_face_model.h"

#include "core/errors.h"

#include <dlib/image_processing.h>
#include <dlib/image_processing/frontal_face_detector.h>
#include <dlib/serialize.h>

#include <filesystem>

namespace fx::detect {

namespace {
using Scanner = dlib::frontal_face_detector;

// dlib's object_detector keeps scratch state while scanning: one per thread, copied from the
// model's (decoding dlib's built-in detector takes about half a second; a copy does not).
Scanner& thread_scanner(const Scanner& prototype) {
  thread_local Scanner scanner = prototype;
  return scanner;
}

dlib::array2d<unsigned char> to_gray(const std::uint8_t* rgb, int w, int h) {
  dlib::array2d<unsigned char> img(h, w);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* p = rgb + (static_cast<std::size_t>(y) * w + x) * 3;
      img[y][x] = static_cast<unsigned char>((299 * p[0] + 587 * p[1] + 114 * p[2]) / 1000);
    }
  return img;
}

std::optional<dlib::rect_detection> best_face(const Scanner& prototype, const dlib::array2d<unsigned char>& img,
                                              double min_score) {
  std::vector<dlib::rect_detection> dets;
  thread_scanner(prototype)(img, dets, min_score);
  if (dets.empty()) return std::nullopt;
  return *std::max_element(dets.begin(), dets.end(),
                           [](const auto& a, const auto& b) { return a.detection_confidence < b.detection_confidence; });
}
}  // namespace

struct DlibFaceModel::Impl {
  dlib::shape_predictor predictor;
  Scanner face_detector = dlib::get_frontal_face_detector();
};

DlibFaceModel::DlibFaceModel(const std::string& path) : impl_(std::make_unique<Impl>()) {
  if (!std::filesystem::exists(path)) throw IoError(path, "dlib shape predictor not found (install Debian's libdlib-data)");
  try {
    dlib::deserialize(path) >> impl_->predictor;
  } catch (const std::exception& e) {
    throw IoError(path, std::string("cannot load dlib shape predictor: ") + e.what());
  }
  if (impl_->predictor.num_parts() != 68)
    throw InvalidInputError(path + ": expected a 68-point shape predictor, got " +
                            std::to_string(impl_->predictor.num_parts()) + " points");
}

DlibFaceModel::~DlibFaceModel() = default;

std::optional<FaceDetection2D> DlibFaceModel::detect(const std::uint8_t* rgb, int w, int h, double min_score) const {
  const auto img = to_gray(rgb, w, h);
  const auto det = best_face(impl_->face_detector, img, min_score);
  if (!det) return std::nullopt;
  const dlib::full_object_detection shape = impl_->predictor(img, det->rect);
  FaceDetection2D out;
  out.box = Eigen::Vector4d(det->rect.left(), det->rect.top(), det->rect.width(), det->rect.height());
  out.score = det->detection_confidence;
  for (int k = 0; k < 68; ++k) {
    // dlib's part coordinates are pixel indices; +0.5 turns them into our pixel-centre convention.
    out.points(k, 0) = shape.part(k).x() + 0.5;
    out.points(k, 1) = shape.part(k).y() + 0.5;
  }
  return out;
}

std::optional<double> DlibFaceModel::face_score(const std::uint8_t* rgb, int w, int h, double min_score) const {
  const auto det = best_face(impl_->face_detector, to_gray(rgb, w, h), min_score);
  if (!det) return std::nullopt;
  return det->detection_confidence;
}

}  // namespace fx::detect
