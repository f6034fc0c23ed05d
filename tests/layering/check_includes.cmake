# Fails when a module includes what ARCHITECTURE.md section 1 forbids it:
#   sim:   Boost, SQLite, sockets, proto/db/server headers
#   proto: Boost, SQLite, db/server headers
#   db:    Boost, server headers
# Run as: cmake -DSOURCE_DIR=<repo> -P check_includes.cmake
set(rules
  "sim|boost/|sqlite3|sys/socket|proto/|db/|CLI/"
  "proto|boost/|sqlite3|sys/socket|db/|CLI/"
  "db|boost/|sys/socket|CLI/")
set(violations "")
foreach(rule IN LISTS rules)
  string(REPLACE "|" ";" parts "${rule}")
  list(POP_FRONT parts module)
  file(GLOB_RECURSE files ${SOURCE_DIR}/${module}/*.hpp ${SOURCE_DIR}/${module}/*.cpp)
  foreach(file IN LISTS files)
    file(STRINGS ${file} includes REGEX "^[ \t]*#[ \t]*include")
    foreach(line IN LISTS includes)
      foreach(forbidden IN LISTS parts)
        string(FIND "${line}" "${forbidden}" at)
        if(NOT at EQUAL -1)
          string(APPEND violations "\n  ${file}: ${line} (${module} must not use ${forbidden})")
        endif()
      endforeach()
    endforeach()
  endforeach()
endforeach()
if(violations)
  message(FATAL_ERROR "module boundary violations:${violations}")
endif()
message(STATUS "module boundaries hold")
