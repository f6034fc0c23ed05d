# swarm_review: replaying a stored session into series and files. No Boost, no socket: both the
# HTTP API (live) and the command line (cli) use it. MCAP files compress with Debian's libzstd and
# check with zlib's CRC32.
file(GLOB REVIEW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
find_package(ZLIB REQUIRED)
find_path(ZSTD_INCLUDE_DIR zstd.h REQUIRED)
find_library(ZSTD_LIBRARY zstd REQUIRED)
add_library(swarm_review STATIC ${REVIEW_SOURCES})
target_include_directories(swarm_review PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..
                                        PRIVATE ${ZSTD_INCLUDE_DIR})
target_link_libraries(swarm_review PUBLIC swarm_db swarm_proto nlohmann_json::nlohmann_json
                                   PRIVATE ${ZSTD_LIBRARY} ZLIB::ZLIB)
