railopt_test(railopt_track_test SOURCES track_psd_test.cc DEPS railopt_track)
