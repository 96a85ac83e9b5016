# A wbc plugin as its own project. Copy this folder, rename, and build against an installed wbc:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/wbc/prefix && cmake --build build
#   wbc_host graph.xml --plugin-path build
cmake_minimum_required(VERSION 3.22)
project(my_wbc_plugin LANGUAGES CXX)
find_package(wbc REQUIRED)
wbc_add_plugin(my_plugin SOURCES scaler.cpp)
