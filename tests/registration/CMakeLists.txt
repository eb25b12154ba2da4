objscan_test(registration_test
  SOURCES cloud_ops_test.cpp fpfh_test.cpp kdtree_test.cpp jacobian_test.cpp global_test.cpp icp_test.cpp
  DEPS objscan::registration objscan::synth objscan::io)
