# Google Benchmark programs. Built in every preset, meaningful only in `release`; never run by ctest.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source IN LISTS bench_sources)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE swarm_db swarm_proto benchmark::benchmark)
endforeach()
target_link_libraries(fuzzy_bench PRIVATE fuzzylite_support)
target_link_libraries(recording_bench PRIVATE nlohmann_json::nlohmann_json)
