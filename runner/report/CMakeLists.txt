# `railopt report`: the HTML page of a study folder, its common sections, and
# the interface of a kind's section (kind_report.h; the sections themselves are
# in runner/kinds/<kind>/).
railopt_upper_library(railopt_report
  SOURCES report.cc study_folder.cc study_outline.cc selection.cc reevaluation.cc text.cc
          page.cc style.cc figures.cc design_table.cc chosen_section.cc kind_report.cc
          verification_section.cc evaluation_stream.cc
  DEPS railopt_design railopt_study railopt_record railopt_report_svg)
