# Benchmark programs: built with the project, never run by CTest (they print CSV).
add_executable(bench_engine bench_engine.cpp)
target_link_libraries(bench_engine PRIVATE pillar_engine)
target_include_directories(bench_engine PRIVATE ../common)
add_executable(bench_analysis bench_analysis.cpp)
target_link_libraries(bench_analysis PRIVATE pillar_engine)
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE pillar_render)
