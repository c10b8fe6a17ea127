// facexfer — options shared by the mesh readers and writers.
#pragma once

#include <cstdint>

namespace fx {

struct ReadParams {
  //! Accept NaN/Inf coordinates instead of rejecting the file. Off by default: a non-finite
  //! coordinate almost always means a broken exporter; `clean` drops such faces if allowed.
  bool allow_non_finite = false;
  //! Upper bound on any element count a file may claim (vertices, faces, corners). Guards
  //! allocation against lying headers; 2^28 (268M) is far above any face scan.
  std::int64_t max_elements = std::int64_t{1} << 28;
};

enum class PlyEncoding { BinaryLittleEndian, BinaryBigEndian, Ascii };

struct WriteParams {
  //! PLY only: encoding of the body.
  PlyEncoding ply_encoding = PlyEncoding::BinaryLittleEndian;
  //! PLY only: store coordinates as float64 (exact round trip) rather than float32 (half size).
  bool ply_double = true;
  //! Write texture coordinates and normals when the mesh has them (PLY writes no normals).
  bool write_uvs = true;
  //! OBJ only.
  bool write_normals = true;
  //! OBJ only: 0 writes every coordinate in its shortest exact form (bit-exact round trip);
  //! n > 0 writes each block (positions, UVs, normals) with the same absolute precision: n
  //! significant digits of its largest magnitude, i.e. every value within 5·10^-n of that
  //! magnitude (9: about 1e-9 of the mesh's extent, beyond float precision, in fewer bytes and
  //! less time; docs/algorithms.md#measured-reasons-for-the-defaults).
  int significant_digits = 0;
};

}  // namespace fx
