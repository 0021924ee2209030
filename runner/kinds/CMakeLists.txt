# The study kinds, one folder each: its parse, run, text and report section, and
# its registration line (RAILOPT_REGISTER_STUDY_KIND). A folder with a
# CMakeLists.txt is a kind (no list to edit); railopt_kinds links them all.
# railopt_kind(NAME SOURCES ... DEPS ...): the kind library railopt_kind_NAME,
# linked whole (its registration line is referenced by nothing).
function(railopt_kind name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  railopt_registrations(railopt_kind_${name} SOURCES ${ARG_SOURCES}
    DEPS railopt_report railopt_study ${ARG_DEPS})
  set_property(GLOBAL APPEND PROPERTY RAILOPT_KINDS railopt_kind_${name})
endfunction()

# Every folder here with a CMakeLists.txt, those another kind builds on first
# (identify reads ride-test's measured spectra), then the rest by name.
file(GLOB folders RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(TRANSFORM folders REPLACE "/CMakeLists.txt$" "")
list(SORT folders)
set(first ride_test)
list(REMOVE_ITEM folders ${first})
foreach(kind ${first} ${folders})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${kind}/CMakeLists.txt)
    add_subdirectory(${kind})
  endif()
endforeach()
get_property(kinds GLOBAL PROPERTY RAILOPT_KINDS)
add_library(railopt_kinds INTERFACE)
target_link_libraries(railopt_kinds INTERFACE ${kinds})
railopt_export(railopt_kinds)
