# A consumer of the installed package, as a user's project would be.
cmake_minimum_required(VERSION 3.16)
project(aniso_consumer C)
find_package(aniso 0.3 REQUIRED)
add_executable(consumer_shared main.c)
target_link_libraries(consumer_shared PRIVATE aniso::aniso)
add_executable(consumer_static main.c)
target_link_libraries(consumer_static PRIVATE aniso::aniso_static)
add_subdirectory(cpp) # the README's C++ quick start, a project of its own
