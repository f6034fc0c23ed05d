# swarm_review: replaying a stored session into series and files. No Boost, no socket: both the
# HTTP API (live) and the command line (cli) use it.
file(GLOB REVIEW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(swarm_review STATIC ${REVIEW_SOURCES})
target_include_directories(swarm_review PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(swarm_review PUBLIC swarm_db nlohmann_json::nlohmann_json)
