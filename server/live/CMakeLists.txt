# swarm_live: HTTP + WebSocket (Boost.Beast/Asio), missions, replay viewers, the cluster; one
# folder per job (ARCHITECTURE.md section 1), the composition root and the roles at the top.
# Beast, Asio and Boost.URL are compiled once, in boost_sources.cpp (separate compilation), and
# stay out of every header that other modules include.
file(GLOB_RECURSE LIVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The build id (live/build_id.hpp) is written at every build, not at configure time.
set(BUILD_ID_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/build_id.cpp)
add_custom_target(swarm_build_id
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${BUILD_ID_CPP}
          -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/build_id.cmake
  BYPRODUCTS ${BUILD_ID_CPP}
  COMMENT "swarmpilot build id")
add_library(swarm_live STATIC ${LIVE_SOURCES} ${BUILD_ID_CPP})
add_dependencies(swarm_live swarm_build_id)
target_include_directories(swarm_live PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
find_package(OpenSSL REQUIRED)  # TLS (--tls-cert), Debian's libssl-dev
# The cluster's NATS client (--nats, `swarmpilot edge`), Debian's libnats-dev. Found by hand: its
# CMake package names a static library that Debian does not ship.
find_path(NATS_INCLUDE_DIR nats/nats.h REQUIRED)
find_library(NATS_LIBRARY nats REQUIRED)
target_link_libraries(swarm_live PUBLIC swarm_review swarm_study swarm_proto Boost::headers Threads::Threads
                                        OpenSSL::SSL OpenSSL::Crypto
                                 PRIVATE nlohmann_json::nlohmann_json ${NATS_LIBRARY})
target_include_directories(swarm_live PRIVATE ${NATS_INCLUDE_DIR})
target_compile_definitions(swarm_live PUBLIC BOOST_BEAST_SEPARATE_COMPILATION
                                             BOOST_ASIO_SEPARATE_COMPILATION
                                             BOOST_ASIO_NO_DEPRECATED)
# The five heaviest Beast/Asio translation units compile in half the time at -O0 than at the dev
# preset's -O1 (about 105 s of a clean CI build on 2 cores), and the tests spend little time in
# them. Debug builds only: release keeps its optimisation everywhere.
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  set_source_files_properties(transport/websocket_session.cpp transport/http_connection.cpp
                              boost_sources.cpp foxglove/foxglove_connection.cpp
                              native/node_socket.cpp cluster/edge_socket.cpp
                              PROPERTIES COMPILE_OPTIONS -O0)
endif()
