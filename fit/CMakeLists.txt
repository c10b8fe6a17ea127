# facexfer_fit: template fitting. The only target that sees Ceres.
find_package(Ceres REQUIRED)

add_library(facexfer_fit STATIC
  fit_types.cpp refine_similarity.cpp outline_pairs.cpp dense_pairs.cpp landmark_pairs.cpp fit_similarity.cpp warps.cpp
  absent_parts.cpp project_skin.cpp slide_skin.cpp closures.cpp skin_triangles.cpp relax_and_smooth.cpp
  tuck_cycles.cpp measure_fit.cpp fit_template.cpp)
facexfer_module(fit ${PROJECT_SOURCE_DIR})
target_link_libraries(facexfer_fit PUBLIC facexfer_core PRIVATE Ceres::ceres $<BUILD_INTERFACE:facexfer_warnings>)
