include(GoogleTest)
# Helpers every suite may use (temp folders, a refused port, the shared data rule).
include_directories(${CMAKE_CURRENT_SOURCE_DIR}/support)
# Test folders mirror the modules; each adds its own executables.
foreach(suite common geometry scene tools metrics bev ego query wire answer mock_model model server clients deploy docs)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt")
    add_subdirectory(${suite})
  endif()
endforeach()
