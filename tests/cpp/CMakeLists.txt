find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
add_executable(beamequip_tests
  test_model.cpp
  test_newmark.cpp
  test_perturbation.cpp
  test_response.cpp
  test_no_alloc.cpp
  test_propagator.cpp
  test_spectrum.cpp
  test_sweep.cpp
  test_batch.cpp
  test_analysis.cpp
  test_envelope.cpp
  test_ritz_pair.cpp
  test_structure.cpp)
target_link_libraries(beamequip_tests PRIVATE beamequip::core GTest::gtest GTest::gtest_main Threads::Threads)
# test_ritz_pair.cpp tests internal helpers of cpp/src (not installed)
target_include_directories(beamequip_tests PRIVATE ${PROJECT_SOURCE_DIR}/cpp/src)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(beamequip_tests PRIVATE -Wall -Wextra -Wpedantic)
  if(BEAMEQUIP_WERROR)
    target_compile_options(beamequip_tests PRIVATE -Werror)
  endif()
endif()
include(GoogleTest)
gtest_discover_tests(beamequip_tests)

# The threaded sweep, spectrum and batches alone, for the ThreadSanitizer run in CI (builds in
# a fraction of the time).
add_executable(beamequip_sweep_tests test_sweep.cpp test_spectrum.cpp test_batch.cpp)
target_link_libraries(beamequip_sweep_tests PRIVATE beamequip::core GTest::gtest GTest::gtest_main
  Threads::Threads)
gtest_discover_tests(beamequip_sweep_tests TEST_PREFIX "tsan.")
