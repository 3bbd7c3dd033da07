# Procedural volumes and image metrics shared by tests, benchmarks and the demo.
add_library(volcast_testing STATIC procedural.cpp image_metrics.cpp peer_workload.cpp)
target_include_directories(volcast_testing PUBLIC include)
target_link_libraries(volcast_testing PUBLIC volcast_model volcast_io PRIVATE volcast_warnings OpenMP::OpenMP_CXX)
