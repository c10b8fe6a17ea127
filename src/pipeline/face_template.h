// facexfer — a template: neutral mesh, expressions in its topology, skin mask and landmarks.
#pragma once

#include "core/deform/expression_contacts.h"
#include "core/landmarks.h"
#include "core/mesh.h"
#include "pipeline/review.h"
#include "pipeline/template_materials.h"

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace fx::pipeline {

//! Which contacts of the template's expressions the transfer keeps (TargetParams::keep_contacts),
//! all in the template's inter-ocular distances (its outer eye corners). Only the eyes: the
//! lips' contacts in ICT's mouth shapes belong to corrective shapes (mouthClose alone presses the
//! lips through each other), and keeping them measured worse (docs/algorithms.md#expression-transfer).
struct TemplateContactParams {
  //! The region: skin within this of an eye's centre (the mean of its six iBUG points).
  double eye_radius_iod = 0.3;
  //! Two region vertices touch in an expression when they come this close, having been
  //! `apart_iod` apart in the neutral; the correction fades out towards vertices that move less
  //! than `still_iod` (ContactParams).
  double touching_iod = 0.015, apart_iod = 0.05, still_iod = 0.001;
  //! A piece that is no skin rides on the region when it comes this close to it (riding_anchors).
  //! On ICT-FaceKit the lashes and the tear line touch the lids (0.000–0.002); the nearest other
  //! piece, the mouth socket, lies 0.24 away, and one of its vertices moves on a blink.
  double riding_reach_iod = 0.01;
};

struct TemplateParams {
  //! Read `expressions/` (false: the neutral only).
  bool load_expressions = true;
  //! Template landmarks: a file (vertex ids, JSON or .pp in the template's frame). Empty:
  //! `landmarks.json` in the template folder, else the ICT layout's
  //! `../FaceXModel/vertex_indices.json`.
  std::string landmarks_file;
  //! Skin vertices whose exposure (vertex_exposure: the fraction of rays within 75° of the normal
  //! that escape the template, its inner pieces included) is below this are hidden: no camera of a
  //! scanner sees them.
  double hidden_below_exposure = 0.1;
  //! Skin less exposed than this but not hidden is the hidden parts' fringe
  //! (FaceTemplate::hidden_fringe): on ICT-FaceKit mostly the entrances of the nostrils, where a
  //! scanner sees a little way in. Where the fit finds a part absent, the fringe joined to it
  //! goes unsnapped with it (fit::FitInput::hidden_fringe). ≤ hidden_below_exposure: no fringe.
  double fringe_below_exposure = 0.2;
  //! Where the hidden parts (2–3 s of ray casting for ICT-FaceKit) are kept between runs, keyed by
  //! the template's geometry and the threshold; empty: computed every time.
  std::string cache_dir;
  //! Where the material groups' looks come from and how shells are written.
  MaterialParams materials;
  //! The expressions' contacts the transfer keeps (FaceTemplate::contacts).
  TemplateContactParams contacts;
};

//! The contacts of a template's expressions (find_template_contacts): found once per template,
//! kept on every target (keep_contacts).
struct TemplateContacts {
  //! In template units; touching 0: none are kept (no eyes found, or no expressions).
  ContactParams params;
  //! Per vertex: the skin around the eyes, whose contacts are kept.
  std::vector<char> region;
  //! Per vertex: the region vertex a riding piece's vertex moves with (riding_anchors), or −1.
  std::vector<int> anchors;
  //! Per expression (as FaceTemplate::expressions): its contact pairs in `region`.
  std::vector<std::vector<std::pair<int, int>>> pairs;
};

struct FaceTemplate {
  //! The folder it was loaded from.
  std::string dir;
  //! As read (polygons, UVs, groups kept).
  Mesh neutral;
  std::vector<std::string> expression_names;  //!< file stems, sorted
  std::vector<Mesh> expressions;              //!< same topology as `neutral`
  std::vector<char> skin;                     //!< per vertex: on the outer skin (what gets fitted)
  //! Per vertex: skin a scanner cannot see (nostril walls, inner lips, the lids' inner margins),
  //! which a target may lack (fit::FitInput::hidden).
  std::vector<char> hidden;
  //! Per vertex: for hidden ones, their exposure against the skin alone (the inner pieces taken
  //! away, as cleaning takes them from a target); -1 for the others.
  std::vector<double> hidden_skin_exposure;
  //! Per vertex: skin that is not hidden but less exposed than TemplateParams::
  //! fringe_below_exposure, wherever it is; the fit uses the fringe joined to an absent part.
  std::vector<char> hidden_fringe;
  //! The look of each material group in the outputs (load_template_materials).
  TemplateMaterials materials;
  LandmarkSet landmarks;  //!< given (vertex ids / file): pair with manual target landmarks
  //! The file `landmarks` came from.
  std::string landmarks_source;
  //! Detected on the template's skin like a target's (triangle ids refer to `neutral.F`): pair
  //! with automatic target landmarks, so the detector's systematic offsets on untextured renders
  //! (brows, eye and mouth contours) cancel out. Empty until detect_template_landmarks().
  LandmarkSet auto_landmarks;
  //! The lips' contact line for the fit (fit::FitInput::inner_lip): the vertices of the given
  //! landmarks' iBUG 60–67 (the inner mouth contour; each landmark's nearest triangle corner), or
  //! empty when `landmarks` lacks one of them.
  std::vector<int> inner_lip;
  //! The lids' margins for the fit (fit::FitInput::lid_margins): per eye whose six given landmarks
  //! (iBUG 36–41, 42–47) are all there, their vertices as for `inner_lip`.
  std::vector<std::array<int, 6>> lid_margins;
  //! Per vertex: its mirror image across the template's plane of left–right symmetry
  //! (template_mirror), −1 where it has none; empty when the given landmarks cannot place the
  //! plane. The fit's ICP pairs both sides of the face alike with it (fit::FitInput::mirror).
  std::vector<int> mirror;
  //! The expressions' contacts: load_template finds them; call find_template_contacts again after
  //! changing `expressions`.
  TemplateContacts contacts;
  //! Per triangle, what the review gate needs (template_review; load_template fills it).
  TemplateReview review;
};

//! The contacts of `tmpl`'s expressions around its eyes (TemplateContactParams), with the template's
//! given landmarks (`tmpl.landmarks`: six iBUG points per eye, the outer corners for the scale).
//! Without them, or without expressions, params.touching is 0 and nothing is kept.
TemplateContacts find_template_contacts(const FaceTemplate& tmpl, const TemplateContactParams& options = {});

//! The template's mirror images (FaceTemplate::mirror): the plane of symmetry through the
//! midpoints of its given left–right landmark pairs (eye and mouth corners), refined on the
//! neutral (mirror_symmetry_plane), then each vertex's nearest vertex to its reflection within
//! 0.01 of the distance between the outer eye corners. Empty without those landmarks, or when
//! the refinement finds no plane within 15° of the landmarks' (a template that is not
//! symmetric).
std::vector<int> template_mirror(const FaceTemplate& tmpl);

//! Loads `dir/neutral.(obj|ply)` and `dir/expressions/*.(obj|ply)` (sorted by file name), marks
//! the skin (the neutral as cleaning keeps it, without welding), reads the landmarks and resolves
//! the materials (load_template_materials) and finds the expressions' contacts
//! (find_template_contacts) and the mirror images (template_mirror). Every
//! expression must have the neutral's vertex count and faces: InvalidInputError naming the file
//! otherwise. Throws IoError when `dir` is not a folder, InvalidInputError when it has no
//! neutral or no template landmarks are found (pass landmarks_file), and what read_mesh,
//! clean_mesh, read_landmarks and load_template_materials throw.
FaceTemplate load_template(const std::string& dir, const TemplateParams& params = {});

}  // namespace fx::pipeline

#include "detect/landmark_backend.h"

namespace fx::pipeline {

//! Bump when the detector's results change, so cached template landmarks are recomputed (4: the
//! ray fix of 2026-12-21 moved them by up to 6e-15 cm, which the fit's later stages amplify; 6:
//! id images drawn on the CPU moved two eye points by a pixel; 7: OSMesa's id images again).
inline constexpr const char* kTemplateLandmarksVersion = "facexfer-template-landmarks-7";

//! Fills `tmpl.auto_landmarks` by running the automatic detector on the template's skin (`model`
//! is needed for dlib). With a `cache_dir`, the result is kept there (`template-<hash>.json`,
//! keyed by the neutral's positions and faces, the skin, the backend and
//! kTemplateLandmarksVersion) and read back on the next run instead of detecting again, which
//! saves the detection's time on every later run
//! (docs/algorithms.md#measured-reasons-for-the-defaults). Returns true when it came from the
//! cache. A cache that cannot be read or written is not an error (the result is detected again,
//! or simply not kept). Throws what detect_landmarks_with throws.
bool detect_template_landmarks(FaceTemplate& tmpl, detect::LandmarkBackend backend, const detect::DlibFaceModel* model,
                               const std::string& cache_dir = "");

}  // namespace fx::pipeline
