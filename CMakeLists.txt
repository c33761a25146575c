cmake_minimum_required(VERSION 3.25)
project(deltaplus VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(DELTAPLUS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DELTAPLUS_NATIVE "Optimise for the build machine's CPU (-march=native)" ON)
option(DELTAPLUS_BENCH "Build the Google Benchmark micro-benchmarks" ON)
option(DELTAPLUS_FUZZ "Build the libFuzzer target (needs clang)" OFF)

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(Python3 COMPONENTS Interpreter)

# Debian's own interpreter carries python3-numpy/-matplotlib/-vtk9; the first python3 on PATH
# may be another one.
if(EXISTS /usr/bin/python3)
  set(DELTAPLUS_PYTHON /usr/bin/python3)
else()
  set(DELTAPLUS_PYTHON ${Python3_EXECUTABLE})
endif()

add_library(deltaplus_options INTERFACE)
target_compile_options(deltaplus_options INTERFACE -Wall -Wextra -Wpedantic)
if(DELTAPLUS_NATIVE AND NOT DELTAPLUS_SANITIZE)
  target_compile_options(deltaplus_options INTERFACE -march=native)
endif()
if(DELTAPLUS_SANITIZE)
  target_compile_options(deltaplus_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(deltaplus_options INTERFACE -fsanitize=address,undefined)
endif()

# Built-in cases, embedded in the binary (deltaplus cases / deltaplus run with no case).
file(GLOB DELTAPLUS_CASE_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cases/*.toml)
set(EMBED_CPP ${CMAKE_BINARY_DIR}/generated/embedded_cases.cpp)
add_custom_command(
  OUTPUT ${EMBED_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${EMBED_CPP} -DCASES_DIR=${CMAKE_SOURCE_DIR}/cases
          -DTOOLS_DIR=${CMAKE_SOURCE_DIR}/tools -P ${CMAKE_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${DELTAPLUS_CASE_FILES} ${CMAKE_SOURCE_DIR}/cmake/embed.cmake ${CMAKE_SOURCE_DIR}/tools/snapshot.py
  COMMENT "Embedding built-in cases")

file(GLOB_RECURSE DELTAPLUS_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/deltaplus/*.cpp)
add_library(deltaplus STATIC ${DELTAPLUS_SOURCES} ${EMBED_CPP})
target_include_directories(deltaplus PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(deltaplus PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt PkgConfig::TOMLPP deltaplus_options)
target_compile_definitions(deltaplus PUBLIC
  DELTAPLUS_VERSION="${PROJECT_VERSION}"
  DELTAPLUS_PYTHON="${DELTAPLUS_PYTHON}"
  EIGEN_DONT_PARALLELIZE)

add_executable(deltaplus_cli app/deltaplus.cpp)
set_target_properties(deltaplus_cli PROPERTIES OUTPUT_NAME deltaplus RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(deltaplus_cli PRIVATE deltaplus CLI11::CLI11)

enable_testing()
add_subdirectory(tests)
if(DELTAPLUS_BENCH)
  add_subdirectory(bench)
endif()
if(DELTAPLUS_FUZZ)
  add_subdirectory(fuzz)
endif()
