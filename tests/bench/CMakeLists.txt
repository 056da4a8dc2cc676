# Benchmarks: one executable per topic.
teleop_add_benchmark(dds_bench SOURCES dds_bench.cpp LIBS teleop::dds teleop::idl fastrtps Threads::Threads)
teleop_add_benchmark(kinematics_bench SOURCES kinematics_bench.cpp LIBS teleop::kinematics teleop::master_lib)
teleop_add_benchmark(dynamics_bench SOURCES dynamics_bench.cpp LIBS teleop::dynamics teleop::master_lib)
