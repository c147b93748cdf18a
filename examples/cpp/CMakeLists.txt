# A C++ program that uses an installed beamequip core:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<prefix of `cmake --install`> && cmake --build build
cmake_minimum_required(VERSION 3.18)
project(beamequip_example LANGUAGES CXX)
find_package(beamequip CONFIG REQUIRED)
add_executable(paper_tuned paper_tuned.cpp)
target_link_libraries(paper_tuned PRIVATE beamequip::core)
add_executable(fe_modes fe_modes.cpp)
target_link_libraries(fe_modes PRIVATE beamequip::core)
