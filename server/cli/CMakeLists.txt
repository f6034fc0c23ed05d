# swarm_cli: `swarmpilot run | lab | fuzzy | sessions | study | serve | version`, CLI11 parsing.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(swarm_cli STATIC ${CLI_SOURCES})
target_include_directories(swarm_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(swarm_cli PUBLIC swarm_live swarm_review swarm_study CLI11::CLI11
                                PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(swarm_cli PRIVATE SWARM_DEFAULT_WEB_DIR="${CMAKE_SOURCE_DIR}/web")

add_executable(swarmpilot main.cpp)
target_link_libraries(swarmpilot PRIVATE swarm_cli)
# Where the README, the Makefile and the Dockerfile look for it: build/<preset>/server/swarmpilot.
set_target_properties(swarmpilot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/server)
