find_package(GTest REQUIRED)
include(GoogleTest)
# Python 3 (standard library only) runs the independent C3D reader of the tests; without it
# those checks are skipped.
find_program(KEYFIT_PYTHON NAMES python3)
if(NOT KEYFIT_PYTHON)
  set(KEYFIT_PYTHON "")
endif()

# Unit and real-file tests: one binary, every *_test.cpp in this folder.
file(GLOB KEYFIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(keyfit_tests ${KEYFIT_TEST_SOURCES} test_support.cpp c3d_builder.cpp)
target_include_directories(keyfit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(keyfit_tests PRIVATE keyfit_core GTest::gtest_main nlohmann_json::nlohmann_json
                                           keyfit_warnings)
target_compile_definitions(keyfit_tests PRIVATE
  KEYFIT_MOCAP_DIR="${KEYFIT_MOCAP_DIR}"
  KEYFIT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  KEYFIT_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs"
  KEYFIT_C3D_CHECKER="${CMAKE_CURRENT_SOURCE_DIR}/c3d_independent_reader.py"
  KEYFIT_PYTHON="${KEYFIT_PYTHON}"
  KEYFIT_PROGRAM="$<TARGET_FILE:keyfit>")
add_dependencies(keyfit_tests keyfit)
gtest_discover_tests(keyfit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# A C3D that keyfit writes reads back, in a second reader written for the tests
# (c3d_independent_reader.py, Python's struct module only), to the same points, gaps and analog
# bytes as the shared C3D it came from.
file(GLOB KEYFIT_SHARED_C3D ${KEYFIT_MOCAP_DIR}/c3d/*.c3d)
if(KEYFIT_PYTHON AND KEYFIT_SHARED_C3D)
  add_test(NAME C3d.IndependentReaderReadsWhatKeyfitWrites
           COMMAND ${KEYFIT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/c3d_independent_reader.py roundtrip
                   $<TARGET_FILE:keyfit> ${CMAKE_CURRENT_BINARY_DIR} ${KEYFIT_SHARED_C3D})
  set_tests_properties(C3d.IndependentReaderReadsWhatKeyfitWrites PROPERTIES TIMEOUT 300)
endif()

# The installed package and a project that uses it (examples/); not under sanitizers, whose
# runtime the consumer would not link.
if(NOT KEYFIT_SANITIZE)
  add_test(NAME Package.ConsumerBuildsAgainstInstalledKeyfit
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${CMAKE_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${KEYFIT_MOCAP_DIR})
  set_tests_properties(Package.ConsumerBuildsAgainstInstalledKeyfit PROPERTIES TIMEOUT 900)
endif()

# The Node clients' own tests (clients/test/): known answers for the glTF animation evaluator
# that checks keyfit's glTF output. Registered when Node.js is found and scripts/install-clients.sh
# has installed clients/node_modules; once, not again under sanitizers.
find_program(KEYFIT_NODE node)
if(KEYFIT_NODE AND EXISTS ${PROJECT_SOURCE_DIR}/clients/node_modules AND NOT KEYFIT_SANITIZE)
  add_test(NAME Clients.GltfEvaluator COMMAND ${KEYFIT_NODE} --test ${PROJECT_SOURCE_DIR}/clients/test/)
  set_tests_properties(Clients.GltfEvaluator PROPERTIES TIMEOUT 300)
endif()

# Every glTF keyfit writes from every shared BVH, dense and reduced, .gltf and .glb, through the
# Khronos validator (no errors, no warnings). Skipped without Node.js and clients/node_modules.
if(NOT KEYFIT_SANITIZE)
  add_test(NAME Clients.KhronosValidatesGltf
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/clients/validator_check.sh $<TARGET_FILE:keyfit>
                   ${PROJECT_SOURCE_DIR}/clients ${KEYFIT_MOCAP_DIR}/bvh)
  set_tests_properties(Clients.KhronosValidatesGltf PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()

# glTF output in a real client: keyfit_gltf_expected writes a .glb and keyfit's own joint
# positions; Blender imports the .glb and compares (tests/clients/). Skipped without Blender;
# not under sanitizers, whose runtime slows the many files down for nothing Blender checks.
add_executable(keyfit_gltf_expected clients/gltf_expected.cpp)
target_link_libraries(keyfit_gltf_expected PRIVATE keyfit_core keyfit_warnings)
if(NOT KEYFIT_SANITIZE)
  add_test(NAME Clients.BlenderImportsGltf
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/clients/blender_check.sh
                   $<TARGET_FILE:keyfit_gltf_expected> ${CMAKE_CURRENT_SOURCE_DIR}/clients
                   ${KEYFIT_MOCAP_DIR}/bvh)
  set_tests_properties(Clients.BlenderImportsGltf PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()

# The HTML report in a real browser: `reduce --report` opened in headless Chromium through
# playwright-core (tests/clients/report_check.mjs): no console error, no network request, the
# player and the plots drawn, the scrubber moving the figure, the page's curves equal to
# keyfit's; screenshots go to build/tests/artifacts/. Registered when Node.js,
# clients/node_modules and Debian's chromium are there.
if(KEYFIT_NODE AND EXISTS ${PROJECT_SOURCE_DIR}/clients/node_modules/playwright-core
   AND EXISTS /usr/bin/chromium AND NOT KEYFIT_SANITIZE)
  add_test(NAME Clients.ReportInChromium
           COMMAND ${KEYFIT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/clients/report_check.mjs
                   $<TARGET_FILE:keyfit> ${PROJECT_SOURCE_DIR}/clients
                   ${CMAKE_CURRENT_BINARY_DIR}/artifacts ${KEYFIT_MOCAP_DIR})
  set_tests_properties(Clients.ReportInChromium PROPERTIES TIMEOUT 300)
endif()
