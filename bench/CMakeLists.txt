find_package(benchmark REQUIRED)

file(GLOB KEYFIT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
if(KEYFIT_BENCH_SOURCES)
  add_executable(keyfit_bench ${KEYFIT_BENCH_SOURCES})
  target_link_libraries(keyfit_bench PRIVATE keyfit_core benchmark::benchmark_main keyfit_warnings)
  target_compile_definitions(keyfit_bench PRIVATE KEYFIT_MOCAP_DIR="${KEYFIT_MOCAP_DIR}")
endif()

# The methods keyfit is compared with: RDP and greedy insertion with Catmull-Rom tangents,
# uniform spacing, Salient Poses (baselines.h).
add_library(keyfit_baselines STATIC baselines.cpp)
target_include_directories(keyfit_baselines PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(keyfit_baselines PUBLIC keyfit_core PRIVATE keyfit_warnings)

# The quality benchmark: keys kept and error per file, method and tolerance (quality.cpp).
# Run: build/bench/keyfit_quality --help
add_executable(keyfit_quality quality.cpp)
target_link_libraries(keyfit_quality PRIVATE keyfit_baselines CLI11::CLI11
                                             nlohmann_json::nlohmann_json keyfit_warnings)
target_compile_definitions(keyfit_quality PRIVATE KEYFIT_MOCAP_DIR="${KEYFIT_MOCAP_DIR}")

# The filtering benchmark: keyfit's default method against Butterworth and Savitzky-Golay
# filters on clips with noise of known size added (filtering.cpp).
# Run: build/bench/keyfit_filtering --help
add_executable(keyfit_filtering filtering.cpp)
target_link_libraries(keyfit_filtering PRIVATE keyfit_core CLI11::CLI11 keyfit_warnings)
# The private numerics (src/numerics) give its medians, as keyfit's own.
target_include_directories(keyfit_filtering PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(keyfit_filtering PRIVATE KEYFIT_MOCAP_DIR="${KEYFIT_MOCAP_DIR}")

# The baselines' tests. tests/CMakeLists.txt also compiles tests/baselines_test.cpp into
# keyfit_tests (it takes every *_test.cpp), where the file is empty without
# KEYFIT_BASELINE_TESTS; here it is built against keyfit_baselines.
if(KEYFIT_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(keyfit_baseline_tests ${PROJECT_SOURCE_DIR}/tests/baselines_test.cpp
                                       ${PROJECT_SOURCE_DIR}/tests/test_support.cpp)
  target_link_libraries(keyfit_baseline_tests PRIVATE keyfit_baselines GTest::gtest_main
                                                      keyfit_warnings)
  # test_support.cpp needs the mocap folder and the program's path, as in tests/.
  target_compile_definitions(keyfit_baseline_tests PRIVATE KEYFIT_BASELINE_TESTS
                             KEYFIT_MOCAP_DIR="${KEYFIT_MOCAP_DIR}" KEYFIT_PROGRAM="$<TARGET_FILE:keyfit>")
  gtest_discover_tests(keyfit_baseline_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endif()

# The gap-filling benchmark: marker gaps cut from the shared C3D files, filled by keyfit, by
# linear and by cubic spline interpolation, compared with the cut samples (gap_filling.cpp).
# Run: build/bench/keyfit_gap_filling --help
add_executable(keyfit_gap_filling gap_filling.cpp)
target_link_libraries(keyfit_gap_filling PRIVATE keyfit_core CLI11::CLI11 keyfit_warnings)
target_compile_definitions(keyfit_gap_filling PRIVATE KEYFIT_MOCAP_DIR="${KEYFIT_MOCAP_DIR}")

# The automatic tolerance's floors, old against new, on every shared capture (default_floors.cpp).
# Run: build/bench/keyfit_default_floors --help
add_executable(keyfit_default_floors default_floors.cpp)
target_link_libraries(keyfit_default_floors PRIVATE keyfit_core CLI11::CLI11 keyfit_warnings)
target_compile_definitions(keyfit_default_floors PRIVATE KEYFIT_MOCAP_DIR="${KEYFIT_MOCAP_DIR}")

# The contacts benchmark: keys and contact errors with and without contact keeping, and the
# shell distance against a joint tolerance alone (contacts.cpp).
# Run: build/bench/keyfit_contacts [bvh folder]
add_executable(keyfit_contacts contacts.cpp)
target_link_libraries(keyfit_contacts PRIVATE keyfit_core keyfit_warnings)
target_compile_definitions(keyfit_contacts PRIVATE KEYFIT_MOCAP_DIR="${KEYFIT_MOCAP_DIR}")
