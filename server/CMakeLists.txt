# swarm_server: HTTP + WebSocket (Boost.Beast/Asio), the CLI. Beast and Asio are compiled once, in
# beast_asio.cpp (separate compilation), and stay out of every header that other modules include.
file(GLOB SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM SERVER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
# The build id (server/build_id.hpp) is written at every build, not at configure time.
set(BUILD_ID_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/build_id.cpp)
add_custom_target(swarm_build_id
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${BUILD_ID_CPP}
          -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/build_id.cmake
  BYPRODUCTS ${BUILD_ID_CPP}
  COMMENT "swarmpilot build id")
add_library(swarm_server STATIC ${SERVER_SOURCES} ${BUILD_ID_CPP})
add_dependencies(swarm_server swarm_build_id)
target_include_directories(swarm_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(swarm_server PUBLIC swarm_db Boost::headers Threads::Threads CLI11::CLI11
                                   PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(swarm_server PUBLIC BOOST_BEAST_SEPARATE_COMPILATION
                                               BOOST_ASIO_SEPARATE_COMPILATION
                                               BOOST_ASIO_NO_DEPRECATED
                                        PRIVATE SWARM_DEFAULT_WEB_DIR="${CMAKE_SOURCE_DIR}/web")

add_executable(swarmpilot main.cpp)
target_link_libraries(swarmpilot PRIVATE swarm_server)
