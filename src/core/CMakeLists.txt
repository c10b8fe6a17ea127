# facexfer_core: mesh type, I/O, geometry, cleaning. Depends on Eigen and the standard library only.
add_library(facexfer_core STATIC
  errors.cpp
  mesh.cpp
  landmarks.cpp
  io/file_bytes.cpp
  io/text_scan.cpp
  io/obj_io.cpp
  io/ljson_io.cpp
  io/landmark_csv.cpp
  io/ply_header.cpp
  io/ply_io.cpp
  io/ply_write.cpp
  io/mesh_io.cpp
  io/landmark_io.cpp
  io/gltf_read.cpp
  io/gltf_write.cpp
  io/mtl_io.cpp
  io/surface_colour.cpp
  io/csv_rows.cpp
  io/weights_csv.cpp
  geometry/bounding_box.cpp
  geometry/fit_sphere.cpp
  geometry/median.cpp
  geometry/measures.cpp
  geometry/adjacency.cpp
  geometry/boundary_loops.cpp
  geometry/point_triangle.cpp
  geometry/vertex_clustering.cpp
  geometry/triangle_bvh.cpp
  geometry/closest_point.cpp
  geometry/sphere_directions.cpp
  geometry/exposure.cpp
  geometry/layer_gaps.cpp
  geometry/mirror_symmetry.cpp
  geometry/ray_consensus.cpp
  geometry/silhouette.cpp
  geometry/loop_subdivision.cpp
  geometry/close_pairs.cpp
  geometry/edge_path.cpp
  geometry/surface_coverage.cpp
  clean/weld_vertices.cpp
  clean/degenerate_triangles.cpp
  clean/connected_components.cpp
  clean/inner_pieces.cpp
  clean/orient_faces.cpp
  clean/clean_mesh.cpp
  deform/similarity.cpp
  deform/rbf_warp.cpp
  deform/project_to_surface.cpp
  deform/laplacian.cpp
  deform/slide_on_surface.cpp
  deform/relax_folds.cpp
  deform/tuck_behind_target.cpp
  deform/close_lips.cpp
  deform/seat_lids.cpp
  deform/bilateral_smoothing.cpp
  deform/expression_contacts.cpp
  deform/expression_transfer.cpp
)
facexfer_module(core ${PROJECT_SOURCE_DIR}/src)
# The generated core/config.h (version, system data paths).
target_include_directories(facexfer_core PUBLIC $<BUILD_INTERFACE:${FACEXFER_GENERATED_INCLUDE}>)
find_package(nlohmann_json 3 REQUIRED)
find_package(nanoflann REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(Threads REQUIRED)
target_link_libraries(facexfer_core PUBLIC Eigen3::Eigen PRIVATE Threads::Threads nlohmann_json::nlohmann_json nanoflann::nanoflann TinyGLTF::TinyGLTF $<BUILD_INTERFACE:facexfer_warnings>)
