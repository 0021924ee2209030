# Compiling through ccache when it is installed (Debian's ccache). Its cache is
# ccache's own folder (~/.cache/ccache, or $CCACHE_DIR), outside the tree, so
# later builds and fresh clones on the same machine reuse it. Depend mode takes
# the include list from the compiler's -MD output instead of a second
# preprocessor pass, so a miss costs no more than a plain compile.
option(RAILOPT_CCACHE "Compile through ccache when it is installed" ON)
if(RAILOPT_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(RAILOPT_CCACHE_EXECUTABLE ccache)
  if(RAILOPT_CCACHE_EXECUTABLE)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_DEPEND=true
        CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=true ${RAILOPT_CCACHE_EXECUTABLE})
  endif()
endif()

# Compiler options shared by every railopt target.
add_library(railopt_options INTERFACE)
target_compile_options(railopt_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
  -Wnull-dereference -Wdouble-promotion -Wimplicit-fallthrough
  # Nothing in railopt reads errno after a math call; without errno, sqrt is one
  # instruction instead of an instruction, a test and a library call on the hot
  # paths (the orifice flow, the complex solves). IEEE semantics are unchanged.
  -fno-math-errno)
# Eigen runs no threads of its own: the engine parallelizes over evaluations
# (batches, islands, MPI ranks), and an evaluation's matrix products are far too
# small for threads (with OpenMP on, Eigen would split each one and spin).
target_compile_definitions(railopt_options INTERFACE EIGEN_DONT_PARALLELIZE)
if(RAILOPT_WERROR)
  target_compile_options(railopt_options INTERFACE -Werror)
endif()
# The sanitizer builds (ASan+UBSan, TSan, libFuzzer) compile at -O1 with line
# tables only: the reports keep file:line and inlined frames, the build costs
# about a third of -O2 -g, and the tests run at nearly -O2's speed.
if(RAILOPT_SANITIZE OR RAILOPT_TSAN OR RAILOPT_FUZZ)
  target_compile_options(railopt_options INTERFACE -O1 -fno-omit-frame-pointer
    $<IF:$<CXX_COMPILER_ID:Clang>,-gline-tables-only,-g1>)
endif()
if(RAILOPT_SANITIZE)
  target_compile_options(railopt_options INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=all)
  target_link_options(railopt_options INTERFACE -fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC's -Wmaybe-uninitialized gives false positives under the sanitizers' extra
    # code (seen in libstdc++'s std::regex and std::function); it stays on elsewhere.
    target_compile_options(railopt_options INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()
if(RAILOPT_TSAN)
  # ThreadSanitizer sees a data race only in code it instrumented; GCC's libgomp
  # is not, so its barriers read as races. Clang with LLVM's libomp and its
  # Archer tool (OMP_TOOL_LIBRARIES, scripts/test.sh --tsan) tells TSan about
  # OpenMP's synchronization, so the OpenMP batches are checked too.
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RAILOPT_TSAN needs Clang (LLVM's libomp with Archer): CXX=clang++")
  endif()
  if(RAILOPT_SANITIZE OR RAILOPT_FUZZ)
    message(FATAL_ERROR "RAILOPT_TSAN cannot be combined with RAILOPT_SANITIZE or RAILOPT_FUZZ")
  endif()
  target_compile_options(railopt_options INTERFACE -fsanitize=thread)
  target_link_options(railopt_options INTERFACE -fsanitize=thread)
endif()
if(RAILOPT_FUZZ)
  # libFuzzer ships with Clang only (Debian: libclang-rt-14-dev). Every railopt
  # library gets the fuzzer's coverage instrumentation and ASan+UBSan; the fuzz
  # targets alone link libFuzzer's driver (-fsanitize=fuzzer, fuzz/CMakeLists.txt).
  # With RAILOPT_SANITIZE and the tests, the same build serves the unit tests
  # under ASan+UBSan: the coverage callbacks have default definitions in the
  # sanitizer runtime, so a test executable links without the driver.
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RAILOPT_FUZZ needs Clang (CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  target_compile_options(railopt_options INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(railopt_options INTERFACE -fsanitize=address,undefined)
endif()

# Every public railopt header is included as <railopt/LIBRARY/x.h> and is the
# file include/railopt/LIBRARY/x.h, in the tree and installed (P/include/); a
# library's internal headers stay beside its .cc files and are included by a
# path relative to them. tests/layering_test.sh checks the tiers over both.
# railopt_library(NAME TIER SOURCES ... DEPS ...): one static library of the
# folder it is declared in, exported as railopt::<NAME without railopt_>.
function(railopt_library name tier)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE railopt_options)
  # The headers are C++20: a consumer of the installed targets gets it too.
  target_compile_features(${name} PUBLIC cxx_std_20)
  railopt_export(${name})
endfunction()

# railopt_export(NAME): exported (and installed) as railopt::<NAME without railopt_>.
function(railopt_export name)
  string(REGEX REPLACE "^railopt_" "" export_name ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${export_name})
  add_library(railopt::${export_name} ALIAS ${name})
  set_property(GLOBAL APPEND PROPERTY RAILOPT_LIBRARIES ${name})
endfunction()

# railopt_registrations(NAME SOURCES ... DEPS ...): a library of registration
# lines (models, study kinds: static objects that add themselves to a registry),
# NAME, linked whole by whoever links it: nothing references a registration, so
# a plain static link would drop it. NAME is an interface target over the
# archive NAME_objects.
function(railopt_registrations name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  railopt_library(${name}_objects registration SOURCES ${ARG_SOURCES} DEPS ${ARG_DEPS})
  add_library(${name} INTERFACE)
  # By its railopt:: name, which the build (an alias) and the installed package
  # (an imported target) both define: a name inside $<LINK_LIBRARY:...> is not
  # rewritten on export.
  string(REGEX REPLACE "^railopt_" "railopt::" objects ${name}_objects)
  target_link_libraries(${name} INTERFACE "$<LINK_LIBRARY:WHOLE_ARCHIVE,${objects}>")
  railopt_export(${name})
endfunction()

# railopt_core_library(NAME SOURCES ... DEPS ...): a core-physics library under src/.
function(railopt_core_library name)
  railopt_library(${name} core ${ARGN})
endfunction()

# railopt_upper_library(NAME SOURCES ... DEPS ...): a library of an upper layer
# (optim/, identify/, runner/).
function(railopt_upper_library name)
  railopt_library(${name} upper ${ARGN})
endfunction()

# railopt_test(NAME SOURCES ... DEPS ... [LABELS label] [PROPERTIES ...]
#              [FILTER gtest-filter FILTER_LABELS label [FILTER_PROPERTIES ...]])
# One test executable of a library's tests (one per library: fewer links);
# each of its GoogleTest tests is a ctest test of the same name, labelled
# LABELS ("unit" when not given), except those FILTER matches, which are
# labelled FILTER_LABELS (a library's reproduction or slow suites beside its
# unit tests). PROPERTIES are further ctest properties of the tests LABELS
# labels, FILTER_PROPERTIES of those FILTER matches.
function(railopt_test name)
  cmake_parse_arguments(ARG "" "LABELS;FILTER;FILTER_LABELS"
                        "SOURCES;DEPS;PROPERTIES;FILTER_PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest_main railopt_options)
  target_compile_definitions(${name} PRIVATE RAILOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  set(common WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
  if(ARG_FILTER)
    gtest_discover_tests(${name} ${common} TEST_FILTER "-${ARG_FILTER}"
      PROPERTIES LABELS "${labels}" ${ARG_PROPERTIES})
    gtest_discover_tests(${name} ${common} TEST_FILTER "${ARG_FILTER}"
      PROPERTIES LABELS "${ARG_FILTER_LABELS}" ${ARG_FILTER_PROPERTIES})
  else()
    gtest_discover_tests(${name} ${common} PROPERTIES LABELS "${labels}" ${ARG_PROPERTIES})
  endif()
endfunction()

# railopt_add_domains(DOMAIN ... [ALWAYS FOLDER ...])
# add_subdirectory() of each folder that has a CMakeLists.txt, in the order
# given; a DOMAIN that RAILOPT_ONLY_DOMAINS (when set) does not list is
# skipped, the ALWAYS folders are not.
function(railopt_add_domains)
  cmake_parse_arguments(ARG "" "" "ALWAYS" ${ARGN})
  foreach(domain ${ARG_UNPARSED_ARGUMENTS} ${ARG_ALWAYS})
    if(RAILOPT_ONLY_DOMAINS AND NOT domain IN_LIST RAILOPT_ONLY_DOMAINS
       AND NOT domain IN_LIST ARG_ALWAYS)
      continue()
    endif()
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${domain}/CMakeLists.txt)
      add_subdirectory(${domain})
    endif()
  endforeach()
endfunction()

