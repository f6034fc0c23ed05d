include(GoogleTest)

# Unit tests: one executable per module, through its public API.
function(swarm_unit_test name module_lib)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${name}/*.cpp)
  add_executable(${name}_tests ${sources})
  target_link_libraries(${name}_tests PRIVATE ${module_lib} GTest::gtest_main)
  gtest_discover_tests(${name}_tests TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS unit)
endfunction()

swarm_unit_test(sim swarm_sim)
swarm_unit_test(proto swarm_proto)
swarm_unit_test(db swarm_db)
swarm_unit_test(server swarm_server)
target_link_libraries(proto_tests PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(sim_tests PRIVATE nlohmann_json::nlohmann_json)

# Support for tests that drive the real executable.
add_library(test_support STATIC support/server_process.cpp)
target_include_directories(test_support PUBLIC support)

file(GLOB integration_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/integration/*.cpp)
add_executable(integration_tests ${integration_sources})
target_link_libraries(integration_tests PRIVATE test_support GTest::gtest_main nlohmann_json::nlohmann_json)
add_dependencies(integration_tests swarmpilot)
gtest_discover_tests(integration_tests TEST_PREFIX "integration." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS integration
                                ENVIRONMENT "SWARMPILOT_BIN=$<TARGET_FILE:swarmpilot>")

# The fuzzy controller against the reference engine fuzzylite (Debian's libfuzzylite-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET fuzzylite)
add_library(fuzzylite_support STATIC support/fuzzylite_engine.cpp)
target_include_directories(fuzzylite_support PUBLIC support)
target_link_libraries(fuzzylite_support PUBLIC swarm_sim PkgConfig::FUZZYLITE)
add_executable(reference_tests reference/fuzzylite_reference_test.cpp)
target_link_libraries(reference_tests PRIVATE fuzzylite_support GTest::gtest_main)
gtest_discover_tests(reference_tests TEST_PREFIX "reference." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS unit)

# Module boundaries (DESIGN.md section 1): Debian puts Boost in /usr/include, so the compiler
# cannot hide it from sim/proto/db; this check fails the build's tests when one includes it.
add_test(NAME layering.module_boundaries
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -P
                 ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_includes.cmake)
set_tests_properties(layering.module_boundaries PROPERTIES LABELS unit)

# Browser end-to-end tests: node's test runner driving Debian's Chromium with playwright-core.
find_program(NODE_EXECUTABLE node REQUIRED)
add_test(NAME browser.console
         COMMAND ${NODE_EXECUTABLE} --test --test-reporter=spec
                 ${CMAKE_CURRENT_SOURCE_DIR}/browser/)
set_tests_properties(browser.console PROPERTIES LABELS browser TIMEOUT 300
  ENVIRONMENT "SWARMPILOT_BIN=$<TARGET_FILE:swarmpilot>;SWARM_ARTIFACTS=${CMAKE_BINARY_DIR}/artifacts")

add_subdirectory(bench)
