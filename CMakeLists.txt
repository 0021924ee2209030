cmake_minimum_required(VERSION 3.25)
project(railopt VERSION 0.2.0 LANGUAGES CXX)

# railopt: design engine for active lateral rail-vehicle suspensions.
# Layers (dependencies point down only; tests/layering_test.sh checks it):
#   apps/ (CLI)  ->  runner/ (studies, reports)  ->  optim/    ->  src/ (core physics)
#                                                ->  identify/ ->  src/

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RAILOPT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RAILOPT_TSAN "Build with ThreadSanitizer (Clang; the recorder and batch tests)" OFF)
option(RAILOPT_WERROR "Treat warnings as errors" ON)
option(RAILOPT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RAILOPT_BUILD_BENCH "Build the Google Benchmark target" ON)
option(RAILOPT_FUZZ "Build the libFuzzer targets (Clang only; docs/fuzzing.md)" OFF)
option(RAILOPT_PYTHON "Build the Python package (pybind11; docs/python.md)" ON)
option(RAILOPT_MPI "Build the MPI plugin of distributed studies when MPI is found (docs/distributed.md)" ON)

# Static libraries, position independent so that the Python module (a shared
# object) can link them.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(GNUInstallDirs)
include(cmake/RailoptOptions.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)            # header-only: odeint
find_package(OpenMP REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(src)
add_subdirectory(optim)
add_subdirectory(identify)
add_subdirectory(runner)
add_subdirectory(apps)
# The MPI plugin (mpirun -np N railopt run ...): loaded at run time only, so
# the executable itself links no MPI. Not in the sanitizer builds.
if(RAILOPT_MPI AND NOT RAILOPT_SANITIZE AND NOT RAILOPT_TSAN AND NOT RAILOPT_FUZZ)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    add_subdirectory(mpi)
  endif()
endif()
# The Python package: not in the sanitizer builds, whose runtime a plain
# python3 cannot load.
if(RAILOPT_PYTHON AND NOT RAILOPT_SANITIZE AND NOT RAILOPT_TSAN AND NOT RAILOPT_FUZZ)
  # Debian's interpreter by default, not one found first on PATH (pyenv, conda):
  # python3-numpy, python3-pytest and pybind11-dev are installed for it
  # (scripts/install-deps.sh). -DPython3_EXECUTABLE=... chooses another.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python of the railopt package")
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG REQUIRED)
  add_subdirectory(python)
endif()
# cmake --install: the CLI, the libraries and headers, railoptConfig.cmake and
# railopt.pc (docs/library.md).
include(cmake/RailoptInstall.cmake)

if(RAILOPT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
# The libFuzzer targets (RAILOPT_FUZZ) and, with the tests, their replay
# tests (after enable_testing, so that ctest sees them).
add_subdirectory(fuzz)
if(RAILOPT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
