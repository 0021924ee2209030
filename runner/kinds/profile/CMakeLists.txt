railopt_kind(profile SOURCES profile_kind.cc profile_section.cc profile_study.cc
  DEPS railopt_data railopt_signal)
