# swarm_sim: the pure simulation. Eigen and nlohmann-json (scenario loading) only; no Boost, no I/O
# beyond reading a scenario, no wall clock.
file(GLOB SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(swarm_sim STATIC ${SIM_SOURCES})
target_include_directories(swarm_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_sim PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
# Only scenario.cpp needs the folder of the shipped scenarios.
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/src/scenario.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             SWARM_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
