railopt_test(railopt_core_test SOURCES units_test.cc format_test.cc deadline_test.cc DEPS railopt_core)
