objscan_test(eval_test
  SOURCES association_test.cpp ate_test.cpp rpe_test.cpp tum_reference_test.cpp mesh_eval_test.cpp
          ground_truth_test.cpp report_test.cpp consistency_test.cpp
  DEPS objscan::eval)
