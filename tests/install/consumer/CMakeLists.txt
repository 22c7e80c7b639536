# A user's project: finds the installed kazeslam and detects keypoints with it.
cmake_minimum_required(VERSION 3.25)
project(kazeslam_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(kazeslam REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE kazeslam::scalespace)
