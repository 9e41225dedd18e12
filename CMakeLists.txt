cmake_minimum_required(VERSION 3.16)
project(lrfcal VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LRFCAL_WERROR "Treat warnings as errors" OFF)
option(LRFCAL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LRFCAL_BUILD_EXPERIMENTS "Build the benchmarks and the stand-alone study programs" ON)
# make test-asan: everything built with AddressSanitizer and UBSan.
option(LRFCAL_SANITIZE "Build with -fsanitize=address,undefined" OFF)
# make fuzz: the libFuzzer targets in fuzz/ (clang only), with the sanitizers.
option(LRFCAL_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)
# The field study's "A, MRPT CICP" row (experiments/field_study.cc):
# lrfcal_experiments links mrpt::slam when this is ON and CMake finds MRPT
# (LRFCAL_WITH_MRPT=1 scripts/install_deps.sh installs it). Explicit opt-in:
# OFF (CI, make test) builds the study without it even where MRPT is
# installed. The peer benchmark uses MRPT whenever it is found, either way.
option(LRFCAL_WITH_MRPT "Field study: add MRPT's CICP as a row (needs libmrpt-dev)" OFF)

add_compile_options(-Wall -Wextra)
# __FILE__ (glog's CHECK messages) relative to the tree: no absolute path of
# the build machine in an installed binary (tests/install_test.sh checks).
add_compile_options(-ffile-prefix-map=${PROJECT_SOURCE_DIR}/=)
if(LRFCAL_WERROR)
  add_compile_options(-Werror)
endif()
if(LRFCAL_SANITIZE OR LRFCAL_FUZZ)
  # Any report is fatal (no recovery); float-cast-overflow is not part of
  # gcc's "undefined". _GLIBCXX_ASSERTIONS adds libstdc++'s bounds checks
  # (operator[], front() on empty), which see what ASan cannot: an index
  # past the size but within the capacity.
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow
    -fno-sanitize-recover=all -fno-omit-frame-pointer -D_GLIBCXX_ASSERTIONS)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
if(LRFCAL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LRFCAL_FUZZ needs clang (libFuzzer): "
      "configure with CC=clang CXX=clang++ in a build dir of its own")
  endif()
endif()

find_package(Eigen3 REQUIRED NO_MODULE)
# The oracle tests/pose_fit_test.cc checks FitPose against; no library links it.
find_package(Ceres REQUIRED)
find_package(gflags REQUIRED)
find_package(glog REQUIRED)
# The library uses only the kd-tree. PCL's registration or io components
# pull in Debian's VTK config, which fails without MPI; experiments/ finds
# registration (MPI first) for the peer benchmark alone.
find_package(PCL REQUIRED COMPONENTS common kdtree)
find_package(nlohmann_json 3 REQUIRED)
# Sensor model files and ROS map_server maps are YAML.
find_package(yaml-cpp REQUIRED)
# ROS map images in PNG: libpng gives the samples exactly (16 bits, alpha
# unpremultiplied); cairo's PNG reader, though linked for the plots, gives
# premultiplied 8-bit ARGB, losing a transparent pixel's colour and 16-bit
# precision, both of which map_server's threshold reads.
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
# Plots (lrfcal calibrate --plot): cairo draws PNG, SVG and PDF alike.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_subdirectory(core)
if(LRFCAL_FUZZ)
  # libFuzzer's coverage in the readers' library, which is all the fuzz
  # targets link; the solvers and tests stay uninstrumented, so that the
  # test suite in the same tree (make test-asan) runs at ASan's speed. The
  # sanitizer runtime defines the coverage callbacks for the binaries that
  # do not link libFuzzer.
  target_compile_options(lrfcal_core PRIVATE -fsanitize=fuzzer-no-link)
endif()
add_subdirectory(features)
add_subdirectory(solvers)
add_subdirectory(plot)
# The studies' library and their tool lrfcal_study: a clone's, not the
# product's (nothing of experiments/ is installed, and lrfcal does not link
# it). Built with the tests too, which cover the studies' code (under ASan
# as well); LRFCAL_BUILD_EXPERIMENTS adds the benchmarks and the
# stand-alone study programs.
if(LRFCAL_BUILD_EXPERIMENTS)
  find_package(benchmark REQUIRED)
endif()
if(LRFCAL_BUILD_EXPERIMENTS OR LRFCAL_BUILD_TESTS)
  add_subdirectory(experiments)
endif()
add_subdirectory(apps)
# make install: the libraries as the CMake package lrfcal (lrfcal::lrfcal).
include(cmake/install.cmake)

if(LRFCAL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# One fuzz target per reader: libFuzzer with LRFCAL_FUZZ, else a ctest that
# runs each over its seeds.
add_subdirectory(fuzz)
