# kazeslam_add_module(NAME SOURCES ... [PUBLIC ...] [PRIVATE ...]) defines the library of one module:
# target kazeslam_NAME with alias kazeslam::NAME, the public headers of include/, the private ones of
# src/, the project's warnings, installed and exported for find_package(kazeslam).
function(kazeslam_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(target kazeslam_${name})
  add_library(${target} ${ARG_SOURCES})
  add_library(kazeslam::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME ${target})
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE} $<BUILD_INTERFACE:kazeslam_warnings>)
  install(TARGETS ${target} EXPORT kazeslamTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()
