# Benchmarks are added in bench/CMakeLists.txt
