# The sample-scene generator: a library (tests use its ray caster) and the CLI.
add_library(graft_scenegen apartment.cpp walk.cpp render.cpp generate.cpp export.cpp)
target_include_directories(graft_scenegen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(graft_scenegen PUBLIC graft_scene graft_wire ${OpenCV_LIBS})
target_include_directories(graft_scenegen PUBLIC ${OpenCV_INCLUDE_DIRS})

add_executable(graft-scenegen main.cpp)
target_link_libraries(graft-scenegen PRIVATE graft_scenegen)
