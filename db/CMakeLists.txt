# swarm_db: the SQLite session store. Its headers speak sim's types; proto's byte-order helpers are
# used inside only. Never a socket.
file(GLOB DB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(swarm_db STATIC ${DB_SOURCES})
target_include_directories(swarm_db PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(swarm_db PUBLIC swarm_sim
                               PRIVATE swarm_proto SQLite::SQLite3 nlohmann_json::nlohmann_json
                                       Threads::Threads)
