# Ride-test data in: CSV readers for time histories, measured PSDs and
# wheel/rail profiles; Welch PSDs (FFTW) with equivalent degrees of freedom and
# chi-square bands; profile conicity (eq 2.3.1) and contact-angle constant
# (eq 2.3.2); Gaussian synthesis from a one-sided PSD. See docs/signal.md.
# Above ride: its PSDs are ride::Spectrum.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
railopt_core_library(railopt_signal
  SOURCES csv.cc time_history.cc measured_psd.cc welch.cc profile.cc synthesis.cc fft.cc
          weighting_filter.cc ride_test.cc contact_geometry.cc
  DEPS railopt_ride railopt_core Boost::headers PkgConfig::FFTW3)
