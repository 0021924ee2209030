# Installation and the CMake package. `cmake --install build --prefix P` gives:
#   P/bin/railopt                                  the command line
#   P/lib/librailopt_*.a                           the libraries
#   P/include/railopt/<library>/*.h                their headers
#   P/lib/cmake/railopt/railoptConfig.cmake         find_package(railopt 0.2)
#   P/lib/pkgconfig/railopt.pc                      pkg-config railopt
#   P/share/railopt/studies/                        the studies and their data
# Every library is exported as railopt::<name> (railopt::core, railopt::vehicle,
# railopt::runner, ...); its dependencies are found again by railoptConfig.cmake.
include(CMakePackageConfigHelpers)

get_property(railopt_libraries GLOBAL PROPERTY RAILOPT_LIBRARIES)
set_target_properties(railopt_options PROPERTIES EXPORT_NAME options)
install(TARGETS ${railopt_libraries} railopt_options EXPORT railoptTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS railopt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The public headers: include/ and nothing else (a library's internal headers
# stay beside its sources). The dashboard's are not: it is not installed.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/railopt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        PATTERN serve EXCLUDE)
# The studies and their data: `railopt run vehicle` and railopt.Model("vehicle")
# find them by name (include/railopt/runner/study/study_search.h).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/studies/ DESTINATION ${CMAKE_INSTALL_DATADIR}/railopt/studies)

set(RAILOPT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/railopt)
install(EXPORT railoptTargets NAMESPACE railopt:: DESTINATION ${RAILOPT_CMAKE_DIR})
configure_package_config_file(cmake/railoptConfig.cmake.in
  ${PROJECT_BINARY_DIR}/railoptConfig.cmake INSTALL_DESTINATION ${RAILOPT_CMAKE_DIR})
# 0.x: a minor version may change the API, so only the same minor version is
# compatible (find_package(railopt 0.2) accepts 0.2.*, not 0.3).
write_basic_package_version_file(${PROJECT_BINARY_DIR}/railoptConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/railoptConfig.cmake
              ${PROJECT_BINARY_DIR}/railoptConfigVersion.cmake
        DESTINATION ${RAILOPT_CMAKE_DIR})

# pkg-config: static libraries, so the libraries they need are listed too, in
# link order; relocatable (the prefix relative to the .pc file).
# The registration libraries (models, study kinds) are linked whole, as
# railopt::runner links them (cmake/RailoptOptions.cmake, railopt_registrations).
set(RAILOPT_PC_LIBS " -Wl,--whole-archive")
get_property(railopt_kinds GLOBAL PROPERTY RAILOPT_KINDS)
foreach(registration ${railopt_kinds} railopt_analytic_models railopt_pneumatic_models
                     railopt_vehicle_models)
  if(TARGET ${registration})
    string(APPEND RAILOPT_PC_LIBS " -l${registration}_objects")
  endif()
endforeach()
string(APPEND RAILOPT_PC_LIBS " -Wl,--no-whole-archive")
foreach(library report report_svg design data study record cluster runner_base identify optim
                vehicle signal analytic pneumatic track ride ode model core)
  if(TARGET railopt_${library})
    string(APPEND RAILOPT_PC_LIBS " -lrailopt_${library}")
  endif()
endforeach()
file(RELATIVE_PATH RAILOPT_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)  # "../../"
string(REGEX REPLACE "/$" "" RAILOPT_PC_TO_PREFIX "${RAILOPT_PC_TO_PREFIX}")
configure_file(cmake/railopt.pc.in ${PROJECT_BINARY_DIR}/railopt.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/railopt.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
