facexfer_add_test(fit_tests LABELS "fit" LIBS facexfer_fit SOURCES
  refine_similarity_test.cpp outline_pairs_test.cpp dense_pairs_test.cpp landmark_pairs_test.cpp fit_similarity_test.cpp
  warps_test.cpp absent_parts_test.cpp project_skin_test.cpp slide_skin_test.cpp closures_test.cpp
  skin_triangles_test.cpp relax_and_smooth_test.cpp tuck_cycles_test.cpp measure_fit_test.cpp fit_template_test.cpp)
