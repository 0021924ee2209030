# Identification layer: Ceres fits of model parameters to measured output PSDs,
# through a model's output spectra (include/railopt/model/spectral.h). Depends on src/ only.
# Optional: built when the signal library (chi-square bands) and the vehicle
# (the model whose spectra the identify studies fit) are part of the build.
if(TARGET railopt_vehicle AND TARGET railopt_signal)
  find_package(Ceres REQUIRED)
  railopt_upper_library(railopt_identify
    SOURCES identify.cc identify_inputs.cc identify_setup.cc identify_solve.cc
            identify_covariance.cc identify_diagnostics.cc identify_report.cc
    DEPS railopt_model railopt_signal Ceres::ceres Boost::headers)
endif()
