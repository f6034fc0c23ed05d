# swarm_proto: the wire format. Knows the simulation, never a socket.
file(GLOB PROTO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(swarm_proto STATIC ${PROTO_SOURCES})
target_include_directories(swarm_proto PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_proto PUBLIC swarm_sim nlohmann_json::nlohmann_json)
