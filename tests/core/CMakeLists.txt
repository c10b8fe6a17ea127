facexfer_add_test(core_io_tests LABELS "core;io" SOURCES obj_io_test.cpp ply_io_test.cpp gltf_io_test.cpp staged_folder_test.cpp)
facexfer_add_test(core_tests LABELS "core" SOURCES mesh_test.cpp landmarks_test.cpp geometry_test.cpp clean_test.cpp landmark_io_test.cpp deform_test.cpp transfer_test.cpp)
