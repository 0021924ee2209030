# Study files and study kinds: reading, overrides, running a study, its outputs.
railopt_upper_library(railopt_study
  SOURCES toml_util.cc study_file.cc study_kind.cc study_overrides.cc study_search.cc run.cc
          output.cc case_listing.cc input_files.cc listings.cc study_command.cc
  DEPS railopt_record railopt_runner_base railopt_optim railopt_model
       tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
# Bare study names ("railopt run vehicle") are looked up in the installed
# share/railopt/studies too (study_search.h).
target_compile_definitions(railopt_study PRIVATE
  RAILOPT_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/railopt")
