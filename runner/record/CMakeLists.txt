# The case database of a study folder: recorder, reader, folder lock, and the
# problem that records every evaluation.
railopt_upper_library(railopt_record
  SOURCES folder_lock.cc recorder.cc recorder_sqlite.cc case_reader.cc case_blob.cc case_schema.cc
          recording_problem.cc
  DEPS railopt_cluster railopt_optim SQLite::SQLite3 Threads::Threads OpenMP::OpenMP_CXX)
