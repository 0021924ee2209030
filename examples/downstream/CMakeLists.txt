# A project outside the railopt tree that uses an installed railopt, as a
# downstream user would:
#   cmake -S examples/downstream -B build-downstream -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-downstream
#   build-downstream/railopt_downstream studies/vehicle.toml studies/optimize-gains.toml
# tests/install/install_test.sh builds and runs it against a fresh install.
cmake_minimum_required(VERSION 3.25)
project(railopt_downstream LANGUAGES CXX)

# No C++ standard set here: railopt's targets require C++20 themselves
# (cxx_std_20 in their interface), as a consumer's build should learn from them.

# A cache variable, so that the install test can ask for a version the
# installed package must refuse (0.x: only the same minor version is compatible).
set(RAILOPT_REQUIRED_VERSION 0.2 CACHE STRING "The railopt version find_package() asks for")
find_package(railopt ${RAILOPT_REQUIRED_VERSION} REQUIRED)

add_executable(railopt_downstream main.cc)
# railopt::runner brings the libraries below it (model, vehicle, optim, ...) and
# their third-party dependencies.
target_link_libraries(railopt_downstream PRIVATE railopt::runner)
target_compile_options(railopt_downstream PRIVATE -Wall -Wextra -Wpedantic)
