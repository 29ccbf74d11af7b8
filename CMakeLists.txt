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
option(KEYFIT_FUZZ "Build the libFuzzer targets (tests/fuzz/); needs clang" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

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

if(KEYFIT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "KEYFIT_FUZZ needs clang: configure with CC=clang-14 CXX=clang++-14")
  endif()
  # Everything is instrumented for coverage and checked by ASan and UBSan; the fuzz targets
  # add libFuzzer's main (tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# The HTML report's page, script and style (src/io/report/), embedded into the library as
# string literals (cmake/embed_text.cmake) so that the report needs no file at run time.
set(KEYFIT_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(KEYFIT_REPORT_ASSETS "")
foreach(asset IN ITEMS html:kReportPage css:kReportStyle js:kReportScript)
  string(REPLACE ":" ";" asset "${asset}")
  list(GET asset 0 extension)
  list(GET asset 1 name)
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/src/io/report/report.${extension})
  set(header ${KEYFIT_GENERATED_DIR}/keyfit_report_${extension}.h)
  add_custom_command(OUTPUT ${header}
                     COMMAND ${CMAKE_COMMAND} -DINPUT=${source} -DOUTPUT=${header} -DNAME=${name}
                             -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
                     DEPENDS ${source} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_text.cmake
                     COMMENT "Embedding src/io/report/report.${extension}" VERBATIM)
  list(APPEND KEYFIT_REPORT_ASSETS ${header})
endforeach()

# The library: everything but the command-line driver.
file(GLOB_RECURSE KEYFIT_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(keyfit_core STATIC ${KEYFIT_SOURCES} ${KEYFIT_REPORT_ASSETS})
# Only the report's page includes them.
set_property(SOURCE src/io/report_html.cpp APPEND PROPERTY INCLUDE_DIRECTORIES ${KEYFIT_GENERATED_DIR})
add_library(keyfit::keyfit ALIAS keyfit_core)
target_include_directories(keyfit_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                       PRIVATE src)
# nlohmann_json is header-only and used only inside: an installed keyfit does not need it.
target_link_libraries(keyfit_core PUBLIC Eigen3::Eigen fmt::fmt Threads::Threads
                                  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
                                          $<BUILD_INTERFACE:keyfit_warnings>)
target_compile_definitions(keyfit_core PUBLIC KEYFIT_VERSION="${PROJECT_VERSION}")
target_compile_features(keyfit_core PUBLIC cxx_std_20)
set_target_properties(keyfit_core PROPERTIES EXPORT_NAME keyfit OUTPUT_NAME keyfit)

# The program, at build/keyfit.
file(GLOB KEYFIT_TOOL_SOURCES CONFIGURE_DEPENDS tools/keyfit/*.cpp)
add_executable(keyfit ${KEYFIT_TOOL_SOURCES})
target_link_libraries(keyfit PRIVATE keyfit_core CLI11::CLI11 nlohmann_json::nlohmann_json
                                     keyfit_warnings)
set_target_properties(keyfit PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The package: `cmake --install build --prefix P` installs the library, its headers, the
# program and keyfitConfig.cmake, so that find_package(keyfit) gives keyfit::keyfit
# (examples/ is a project that uses it; docs/library.md).
install(TARGETS keyfit_core EXPORT keyfitTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS keyfit RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/keyfit DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT keyfitTargets NAMESPACE keyfit:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/keyfit)
configure_package_config_file(cmake/keyfitConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/keyfitConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/keyfit
                              PATH_VARS CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/keyfitConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/keyfitConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/keyfitConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/keyfit)
install(FILES LICENSE README.md CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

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
if(KEYFIT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
