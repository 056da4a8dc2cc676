# Benchmarks: one executable per topic.
