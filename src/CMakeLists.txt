add_subdirectory(scalespace)
add_subdirectory(eval)
