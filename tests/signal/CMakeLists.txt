railopt_test(railopt_signal_test
  SOURCES csv_test.cc time_history_test.cc measured_psd_test.cc fft_test.cc welch_test.cc
          profile_test.cc synthesis_test.cc welch_peer_test.cc weighting_filter_test.cc
          ride_test_test.cc contact_geometry_test.cc
  DEPS railopt_signal)
