# One test file per source file of src/core (tests/core/<dir>/<name>_test.cpp tests src/core/<dir>/<name>.cpp).
facexfer_add_test(core_io_tests LABELS "core;io"
  SOURCES io/obj_io_test.cpp io/ply_io_test.cpp io/mesh_io_test.cpp io/gltf_io_test.cpp io/file_bytes_test.cpp
          io/landmark_io_test.cpp io/ljson_io_test.cpp io/landmark_csv_test.cpp io/weights_csv_test.cpp io/mtl_io_test.cpp io/surface_colour_test.cpp)
facexfer_add_test(core_tests LABELS "core"
  SOURCES mesh_test.cpp landmarks_test.cpp
          geometry/measures_test.cpp geometry/bounding_box_test.cpp geometry/median_test.cpp geometry/fit_sphere_test.cpp geometry/adjacency_test.cpp
          geometry/boundary_loops_test.cpp geometry/triangle_bvh_test.cpp geometry/closest_point_test.cpp
          geometry/vertex_clustering_test.cpp geometry/exposure_test.cpp geometry/layer_gaps_test.cpp geometry/mirror_symmetry_test.cpp
          geometry/close_pairs_test.cpp geometry/edge_path_test.cpp geometry/ray_consensus_test.cpp geometry/silhouette_test.cpp geometry/loop_subdivision_test.cpp
          geometry/surface_coverage_test.cpp
          clean/weld_vertices_test.cpp clean/degenerate_triangles_test.cpp clean/connected_components_test.cpp
          clean/inner_pieces_test.cpp clean/orient_faces_test.cpp clean/clean_mesh_test.cpp
          deform/similarity_test.cpp deform/rbf_warp_test.cpp deform/project_to_surface_test.cpp deform/laplacian_test.cpp
          deform/slide_on_surface_test.cpp deform/relax_folds_test.cpp deform/bilateral_smoothing_test.cpp
          deform/expression_transfer_test.cpp deform/expression_contacts_test.cpp deform/tuck_behind_target_test.cpp
          deform/close_lips_test.cpp deform/seat_lids_test.cpp)
