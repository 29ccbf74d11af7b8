# A program built against an installed keyfit, as a pipeline would embed it:
#   cmake --install build --prefix /opt/keyfit
#   cmake -S examples -B build-example -DCMAKE_PREFIX_PATH=/opt/keyfit
#   cmake --build build-example && build-example/reduce_summary walk.bvh
cmake_minimum_required(VERSION 3.25)
project(keyfit_example LANGUAGES CXX)

find_package(keyfit 0.1 REQUIRED)

add_executable(reduce_summary reduce_summary.cpp)
target_compile_features(reduce_summary PRIVATE cxx_std_20)
target_link_libraries(reduce_summary PRIVATE keyfit::keyfit)
