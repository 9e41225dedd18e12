# A program that uses lrfcal as an installed library. Build it against an
# install prefix:
#   cmake -S examples/calibrate_one -B build-example -DCMAKE_PREFIX_PATH=/usr/local
#   cmake --build build-example
cmake_minimum_required(VERSION 3.16)
project(calibrate_one LANGUAGES CXX)

find_package(lrfcal REQUIRED)

add_executable(calibrate_one main.cc)
target_link_libraries(calibrate_one PRIVATE lrfcal::lrfcal)
