# CMAKE_PROJECT_INCLUDE for interface packages built against the ROS 2 PyPI wheels.
#
# The wheels' exported CMake targets list include directories of the image they
# were built in (/opt/python/...), which do not exist here; CMake refuses an
# imported target with a missing INTERFACE_INCLUDE_DIRECTORIES entry.  Once the
# top-level CMakeLists.txt has run (and so every find_package), drop the
# entries that do not exist from every imported target; nothing else changes.

function(_planar_kinematics_drop_missing_includes)
  get_directory_property(_targets DIRECTORY "${CMAKE_SOURCE_DIR}" IMPORTED_TARGETS)
  foreach(_target IN LISTS _targets)
    get_target_property(_dirs ${_target} INTERFACE_INCLUDE_DIRECTORIES)
    if(NOT _dirs)
      continue()
    endif()
    set(_kept)
    foreach(_dir IN LISTS _dirs)
      # Generator expressions are kept: they are evaluated later.
      if(_dir MATCHES "^\\$<" OR EXISTS "${_dir}")
        list(APPEND _kept "${_dir}")
      endif()
    endforeach()
    set_target_properties(${_target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_kept}")
  endforeach()
endfunction()

cmake_language(DEFER DIRECTORY "${CMAKE_SOURCE_DIR}" CALL _planar_kinematics_drop_missing_includes)
