# libFuzzer targets, one per reader (docs/user-guide.md, "Robustness"; scripts/fuzz.sh runs
# them). Configured with -DKEYFIT_FUZZ=ON and clang (CC=clang-14 CXX=clang++-14): the library
# is built with -fsanitize=fuzzer-no-link,address,undefined and each target links libFuzzer.
#
# Adding a reader's target is a file NAME_fuzz.cpp here (LLVMFuzzerTestOneInput over the
# reader's parse function, then keyfit_fuzz::check_* on what it returns) and one line below.
# Its seeds: crafted files in seeds/NAME/, shared files named in scripts/fuzz.sh's table.
function(keyfit_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE keyfit_core keyfit_warnings)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endfunction()

keyfit_add_fuzzer(bvh_fuzz)
keyfit_add_fuzzer(keys_json_fuzz)
keyfit_add_fuzzer(asf_fuzz)
keyfit_add_fuzzer(amc_fuzz)
keyfit_add_fuzzer(c3d_fuzz)
keyfit_add_fuzzer(gltf_fuzz)
