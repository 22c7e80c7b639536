# One place for the warning flags every kazeslam target uses.
add_library(kazeslam_warnings INTERFACE)
target_compile_options(kazeslam_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>
  $<$<AND:$<CXX_COMPILER_ID:GNU,Clang>,$<BOOL:${KAZESLAM_WARNINGS_AS_ERRORS}>>:-Werror>)
install(TARGETS kazeslam_warnings EXPORT kazeslamTargets)

# Tests spell hand-computed values with mixed int/float literals, so they go without -Wconversion.
add_library(kazeslam_test_warnings INTERFACE)
target_compile_options(kazeslam_test_warnings INTERFACE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow>)
