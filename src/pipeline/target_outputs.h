// facexfer — writing one computed target: meshes, expressions, glb, landmarks, report, preview.
#pragma once

#include "pipeline/target.h"

#include <string>

namespace fx::pipeline {

//! The cleaned target for the viewer's overlay, relative to a target's folder. In a folder of its
//! own, so that no target name can collide with it (`<name>.glb` sits beside `overlay/`).
inline constexpr const char* kOverlayGlb = "overlay/target.glb";

//! What goes into a target's folder besides landmarks.json, target_landmarks.json and report.json.
struct OutputParams {
  bool expressions = true;  //!< every template expression, in each mesh format chosen below
  bool obj = true;          //!< neutral.obj and expressions/<name>.obj (with the template's .mtl and maps)
  bool ply = false;         //!< neutral.ply and expressions/<name>.ply
  bool glb = true;          //!< <name>.glb (neutral + expressions as named morph targets) and kOverlayGlb
  //! kOverlayGlb (the viewer's overlay) of a denser target is a clustered stand-in of this many triangles.
  int overlay_triangles = 200000;
  std::string animation_csv;  //!< weights file (frame,name,weight) → animation in the .glb
  int sweep_frames = 0;       //!< > 0 and no CSV: each expression 0→1→0 over this many frames
  double fps = 30;            //!< frames per second of the animation
  bool frames = false;        //!< also frames/frame_NNNNN.obj for every animation frame
  bool preview = true;        //!< preview.png: target + landmarks, fit, distance heat map, expressions
  //! The measured size and time behind it: docs/algorithms.md#measured-reasons-for-the-defaults.
  int significant_digits = 9;  //!< of coordinates in OBJ files: finer than any scan, and smaller files
  //! > 1: the preview is drawn on a thread of its own while the files are written (the same
  //! files). 1 in a batch, whose workers already use the cores.
  int threads = 1;
};

//! Writes `out_dir` (each mesh file as `params` choose): `neutral.obj` (template topology, vertex
//! order, faces, UVs, groups; target frame and units), `expressions/<name>.obj`, `<name>.glb`,
//! `overlay/target.glb`, `landmarks.json`
//! (`r.fitted_landmarks`), `target_landmarks.json` (the landmarks the fit used), `preview.png`
//! and, last, `report.json` — as one folder that appears complete or not at all. An earlier
//! output there is replaced; any other existing folder is refused (IoError) before anything is
//! written. Returns its stages' seconds and "total" (the target's stages and these), which
//! report.json lists after `r.seconds`. Throws IoError (refused folder, a
//! write that fails), ParseError/InvalidInputError for a bad animation CSV, RenderError for the
//! preview.
StageSeconds write_target(const FaceTemplate& tmpl, const TargetResult& r, const std::string& out_dir,
                          const OutputParams& params = {});

//! Throws IoError when `out_dir` exists and may not be replaced by write_target (call before the
//! work, so a refused folder costs nothing).
void check_output_folder(const std::string& out_dir);

//! True when `dir` holds a complete output of write_target (its report.json), so it may be
//! skipped by a resumed batch or replaced by a new fit.
bool is_target_output(const std::string& dir);

//! An earlier output or an empty folder: write_target may replace it (anything else is refused).
//! Throws nothing.
bool replaceable_output(const std::string& dir);

}  // namespace fx::pipeline
