# swarm_study: operator studies (the protocol of an experiment with participants, the order of
# their trials, their groups, their records and exports). Its conditions are scenarios (sim), its
# records live in the session store (db) and its measures come from the recorded sessions
# (review). No Boost, no socket: the live server and the command line use it.
file(GLOB STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(swarm_study STATIC ${STUDY_SOURCES})
target_include_directories(swarm_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(swarm_study PUBLIC swarm_sim swarm_db swarm_review
                                  PRIVATE nlohmann_json::nlohmann_json)
