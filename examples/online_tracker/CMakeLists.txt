# A project of its own that uses an installed nova — copy this folder to start yours:
#   cmake --install build --prefix /opt/nova
#   cmake -S examples/online_tracker -B /tmp/ex -DCMAKE_PREFIX_PATH=/opt/nova && cmake --build /tmp/ex
#   /tmp/ex/online_tracker /opt/nova/share/... or any preset, and a KITTI tracking folder
cmake_minimum_required(VERSION 3.22)
project(nova_online_tracker_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(nova 0.1 REQUIRED)
add_executable(online_tracker main.cpp)
target_link_libraries(online_tracker PRIVATE nova::api)
