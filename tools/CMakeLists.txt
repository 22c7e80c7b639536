add_subdirectory(kazeslam)
