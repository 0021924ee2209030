# The case database of a study folder: recorder, reader, folder lock, and the
# problem that records every evaluation.
railopt_upper_library(railopt_record
  SOURCES folder_lock.cc recorder.cc recorder_sqlite.cc case_reader.cc case_blob.cc case_schema.cc
          recording_problem.cc
  DEPS railopt_cluster railopt_optim SQLite::SQLite3 Threads::Threads OpenMP::OpenMP_CXX)

# The loadable SQLite extension with railopt_value: other SQLite programs (the
# sqlite3 shell, Python's sqlite3) read the case_values view through it.
# Installed to lib/railopt/; docs/recorder.md.
add_library(railopt_sqlite MODULE sqlite_extension.cc)
set_target_properties(railopt_sqlite PROPERTIES PREFIX "" UNITY_BUILD OFF)
target_include_directories(railopt_sqlite PRIVATE ${SQLite3_INCLUDE_DIRS})
target_link_libraries(railopt_sqlite PRIVATE railopt_options)
install(TARGETS railopt_sqlite LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/railopt)
