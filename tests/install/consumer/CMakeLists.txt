# A project of someone else's that uses the installed facexfer package (tests/install/install_test.sh).
cmake_minimum_required(VERSION 3.20)
project(facexfer_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(facexfer 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE facexfer::pipeline)
