add_subdirectory(scalespace)
add_subdirectory(eval)
add_subdirectory(io)
add_subdirectory(render)
