# The load tool (issue 7): K observers against a running server, a JSON report.
add_executable(swarm_load swarm_load.cpp)
target_link_libraries(swarm_load PRIVATE swarm_live nlohmann_json::nlohmann_json CLI11::CLI11)

# The tool itself, briefly, against a dev server: it must connect, count and report.
add_test(NAME load.smoke COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_load.sh 200 5 2)
set_tests_properties(load.smoke PROPERTIES LABELS integration TIMEOUT 120
                     ENVIRONMENT "SWARMPILOT_BUILD=${CMAKE_BINARY_DIR}")

# A burst of observers with the default options, and refusals retried as the server tells.
add_test(NAME load.burst COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_burst.sh)
set_tests_properties(load.burst PROPERTIES LABELS integration TIMEOUT 300
                     ENVIRONMENT "SWARMPILOT_BUILD=${CMAKE_BINARY_DIR}")
