find_package(benchmark REQUIRED)

file(GLOB KEYFIT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
if(KEYFIT_BENCH_SOURCES)
  add_executable(keyfit_bench ${KEYFIT_BENCH_SOURCES})
  target_link_libraries(keyfit_bench PRIVATE keyfit_core benchmark::benchmark_main keyfit_warnings)
  target_compile_definitions(keyfit_bench PRIVATE KEYFIT_MOCAP_DIR="${KEYFIT_MOCAP_DIR}")
endif()
