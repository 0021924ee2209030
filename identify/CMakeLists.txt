# Identification layer: Ceres fits of model parameters to measured output PSDs,
# through a model's output spectra (src/model/spectral.h). Depends on src/ only.
# Optional: built when the signal library (chi-square bands) and the vehicle
# (the model whose spectra the identify studies fit) are part of the build.
if(TARGET railopt_vehicle AND TARGET railopt_signal)
  find_package(Ceres REQUIRED)
  railopt_upper_library(railopt_identify
    SOURCES identify.cc
    DEPS railopt_model railopt_signal Ceres::ceres Boost::headers)
endif()
