# An outside project that uses an installed animix through find_package.
cmake_minimum_required(VERSION 3.16)
project(animix_consumer C)
find_package(animix 0.1 REQUIRED)
add_executable(consumer_static consumer.c)
target_link_libraries(consumer_static PRIVATE animix::animix)
add_executable(consumer_shared consumer.c)
target_link_libraries(consumer_shared PRIVATE animix::animix_shared)
