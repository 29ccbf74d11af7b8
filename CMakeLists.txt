cmake_minimum_required(VERSION 3.25)
project(keyfit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(KEYFIT_WERROR "Treat compiler warnings as errors" ON)
option(KEYFIT_BUILD_TESTS "Build the tests" ON)
option(KEYFIT_BUILD_BENCHMARKS "Build the benchmarks" ON)
set(KEYFIT_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")

# Every dependency is a Debian package; nothing is downloaded.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)

add_library(keyfit_warnings INTERFACE)
target_compile_options(keyfit_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                 -Wno-sign-conversion -Wnon-virtual-dtor
                                                 -Wold-style-cast -Wcast-align -Woverloaded-virtual)
if(KEYFIT_WERROR)
  target_compile_options(keyfit_warnings INTERFACE -Werror)
endif()
# GCC 12 reports false -Wrestrict positives inside std::string at -O2 (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(keyfit_warnings INTERFACE -Wno-restrict)
endif()
if(KEYFIT_SANITIZE)
  add_compile_options(-fsanitize=${KEYFIT_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${KEYFIT_SANITIZE})
  # GCC's flow analysis under sanitizers reports uninitialised members inside std::regex and
  # std::function that are not there; the normal build keeps the warning.
  target_compile_options(keyfit_warnings INTERFACE -Wno-maybe-uninitialized)
endif()

# The library: everything but the command-line driver.
file(GLOB_RECURSE KEYFIT_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(keyfit_core STATIC ${KEYFIT_SOURCES})
target_include_directories(keyfit_core PUBLIC include PRIVATE src)
target_link_libraries(keyfit_core PUBLIC Eigen3::Eigen fmt::fmt Threads::Threads
                                  PRIVATE nlohmann_json::nlohmann_json keyfit_warnings)
target_compile_definitions(keyfit_core PUBLIC KEYFIT_VERSION="${PROJECT_VERSION}")

# The program, at build/keyfit.
file(GLOB KEYFIT_TOOL_SOURCES CONFIGURE_DEPENDS tools/keyfit/*.cpp)
add_executable(keyfit ${KEYFIT_TOOL_SOURCES})
target_link_libraries(keyfit PRIVATE keyfit_core CLI11::CLI11 nlohmann_json::nlohmann_json
                                     keyfit_warnings)
set_target_properties(keyfit PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# ../shared/mocap holds real captures used by tests and benchmarks; it is never copied here.
set(KEYFIT_MOCAP_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/mocap" CACHE PATH
    "Folder of real capture files (bvh/, asf-amc/, c3d/)")

if(KEYFIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(KEYFIT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
