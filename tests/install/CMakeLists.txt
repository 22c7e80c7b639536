# find_package(kazeslam) from a separate project: install into a prefix in the build tree, configure and
# build the consumer against it, run it.
set(prefix ${CMAKE_CURRENT_BINARY_DIR}/prefix)
set(consumer_build ${CMAKE_CURRENT_BINARY_DIR}/consumer)
add_test(NAME install.find_package
  COMMAND ${CMAKE_COMMAND}
    -DPROJECT_BUILD=${PROJECT_BINARY_DIR} -DPREFIX=${prefix}
    -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DCONSUMER_BUILD=${consumer_build}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_install.cmake)
set_tests_properties(install.find_package PROPERTIES TIMEOUT 600)
