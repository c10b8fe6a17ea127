// facexfer — Wavefront material libraries (.mtl), as OBJ files name them with `mtllib`.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace fx {

//! One `newmtl` block: the statements that say what a surface looks like. Defaults are what a
//! block without the statement means (Wavefront's own, as Blender's importer reads them).
struct MtlMaterial {
  std::string name;
  Eigen::Vector3d diffuse{0.8, 0.8, 0.8};   //!< Kd, linear RGB in [0, 1]
  Eigen::Vector3d specular{0.0, 0.0, 0.0};  //!< Ks
  double shininess = 0.0;                   //!< Ns, the Phong exponent (0–1000)
  double opacity = 1.0;                     //!< d, or 1 − Tr
  std::string diffuse_map;                  //!< map_Kd's file name as written (options dropped), or empty
};

//! Parses the text of a .mtl file (`path` names it in errors). Unknown statements (illum, Ka, Ni,
//! Tf, other maps) are skipped. Throws ParseError naming `path` and the line for a statement
//! outside a `newmtl` block, a colour or number that does not parse or lies outside its range, a
//! `newmtl` without a name or with a name used before.
std::vector<MtlMaterial> parse_mtl(const std::string& text, const std::string& path);

//! read_file_bytes then parse_mtl. Throws IoError when the file cannot be read.
std::vector<MtlMaterial> read_mtl(const std::string& path);

}  // namespace fx
