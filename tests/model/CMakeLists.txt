railopt_test(railopt_model_test SOURCES model_test.cc parameter_test.cc thread_instances_test.cc DEPS railopt_model)
