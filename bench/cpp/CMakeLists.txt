find_package(benchmark REQUIRED)
add_executable(beamequip_bench bench_core.cpp)
target_link_libraries(beamequip_bench PRIVATE beamequip::core benchmark::benchmark)
