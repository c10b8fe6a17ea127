# The facexfer executable: option parsing (CLI11), the environment, one library call per command.
find_package(CLI11 REQUIRED)

add_executable(facexfer main.cpp environment.cpp mesh_summary.cpp command_mesh.cpp command_landmarks.cpp command_fit.cpp
               command_batch.cpp command_compare.cpp)
target_include_directories(facexfer PRIVATE ${PROJECT_SOURCE_DIR}/src)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(facexfer PRIVATE facexfer_pipeline CLI11::CLI11 nlohmann_json::nlohmann_json facexfer_warnings)
# The binary sits at the top of the build tree: build/facexfer.
set_target_properties(facexfer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
