# One library per module (COLMAP style); each folder has one public header.
foreach(module common geometry scene tools metrics bev ego query answer wire)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt")
    add_subdirectory(${module})
  endif()
endforeach()

# Everything in core, for executables that want it all.
add_library(graft_core INTERFACE)
foreach(module common geometry scene tools metrics bev ego query answer wire)
  if(TARGET graft_${module})
    target_link_libraries(graft_core INTERFACE graft_${module})
  endif()
endforeach()
