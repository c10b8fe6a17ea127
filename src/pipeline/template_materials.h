// facexfer — what each material group of a template looks like in the outputs: its MTL colours
// and maps as glTF PBR materials, and which groups are see-through render shells.
#pragma once

#include "core/io/gltf_io.h"
#include "core/mesh.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace fx::pipeline {

//! How the template's see-through shells (render helpers such as ICT's eye occlusion, eye blend
//! and lacrimal fluid) go into the .glb.
enum class ShellMode {
  Transparent,  //!< blended, with the opacity the material file gives
  Drop,         //!< left out of the .glb and the preview
  Opaque,       //!< like any other group (what a plain MTL says)
};

//! Parses "transparent", "drop" or "opaque". Throws InvalidInputError naming the value otherwise.
ShellMode parse_shell_mode(const std::string& text);

struct MaterialParams {
  //! The template's .mtl. Empty: each `mtllib` of its neutral OBJ, looked for beside it, in the
  //! folder above and in that folder's sub-folders (ICT-FaceKit keeps it in ../FaceXModel/).
  std::string mtl_file;
  //! The look file (JSON; docs/formats.md#template-materials): which groups are shells, their
  //! opacity, display colours. Empty: `materials.json` in the template folder if there, else the
  //! built-in one (data/template_materials.json), whose entries apply to the groups a template
  //! has by those names.
  std::string look_file;
  ShellMode shells = ShellMode::Transparent;
};

struct TemplateMaterials {
  //! One per material name of the neutral's face groups, in order of first use, then one
  //! "<name>.clear" per group whose look has `clear_over` (where that shell bulges away from the
  //! group beneath: the cornea); empty when the neutral names no material (the outputs then get
  //! one skin material).
  std::vector<GlbMaterial> materials;
  std::vector<std::string> shells;  //!< the names among them that are shells
  std::string mtl_path;             //!< the .mtl read; empty when none was found or named
  std::string look_source;          //!< the look file read, or "built-in"
  //! Files the OBJ outputs refer to, to be copied beside them: the .mtl (under its `mtllib`
  //! name) and each map it names by a relative path.
  struct ShippedFile {
    std::string from;  //!< where it is
    std::string as;    //!< its path relative to the output folder
  };
  std::vector<ShippedFile> shipped;
  //! What did not resolve (a group the .mtl lacks, a map that is not there): said, not fatal.
  std::vector<std::string> warnings;
  //! Per triangle of the neutral: its material's index in `materials` (-1: none).
  std::vector<int> triangle_material;
};

//! Resolves the materials of a template whose neutral is `neutral` read from `template_dir`.
//! PBR from MTL: base colour = Kd (a map_Kd image instead, factor 1); roughness from the Phong
//! exponent by Walter et al. 2007's Beckmann match α = sqrt(2 / (Ns + 2)), roughness = sqrt(α),
//! raised towards 1 as the specular strength max(Ks) falls below 0.5 (a surface without a
//! highlight is matte); opacity = d. The look file then overrides colour and opacity by name.
//! Throws IoError / ParseError naming the file when a given .mtl or look file cannot be read or is
//! malformed; a .mtl only named by `mtllib` and not found is a warning.
TemplateMaterials load_template_materials(const Mesh& neutral, const std::string& template_dir,
                                          const MaterialParams& params = {});

//! Per triangle of the neutral: the linear RGB it is drawn with and whether it is drawn at all,
//! for a picture without blending: dropped groups and those more clear than opaque (opacity
//! below 0.5: blended shells, a cornea) are not drawn, the others solid.
//! Triangles without a material get `fallback`.
struct TriangleLooks {
  Eigen::MatrixX3d colour;
  std::vector<char> drawn;
};
TriangleLooks triangle_looks(const TemplateMaterials& m, Eigen::Index triangles, const Eigen::Vector3d& fallback);

}  // namespace fx::pipeline
