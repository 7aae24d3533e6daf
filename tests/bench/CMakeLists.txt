# Benchmark programs: built with the project; CTest runs them only to check their command line
# (they print CSV, and take minutes).
add_executable(bench_engine bench_engine.cpp)
target_link_libraries(bench_engine PRIVATE pillar_engine)
target_include_directories(bench_engine PRIVATE ../common)
add_executable(bench_analysis bench_analysis.cpp)
target_link_libraries(bench_analysis PRIVATE pillar_engine)
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE pillar_render)
add_executable(bench_packing bench_packing.cpp)
target_link_libraries(bench_packing PRIVATE pillar_engine)
add_executable(bench_sleep bench_sleep.cpp)
target_link_libraries(bench_sleep PRIVATE pillar_engine)
add_executable(bench_work_precision bench_work_precision.cpp)
target_link_libraries(bench_work_precision PRIVATE pillar_report)
add_executable(bench_layout bench_layout.cpp)
target_link_libraries(bench_layout PRIVATE pillar_engine)
add_executable(bench_threads bench_threads.cpp)
target_link_libraries(bench_threads PRIVATE pillar_engine)
add_executable(bench_host bench_host.cpp)
target_link_libraries(bench_host PRIVATE pillar_engine Threads::Threads)

# Each program prints its options for --help and refuses one it does not know (before it runs
# anything: a misspelt option must not start a benchmark that runs for minutes).
foreach(bench bench_engine bench_analysis bench_render bench_packing bench_sleep bench_work_precision bench_layout
        bench_threads bench_host)
  add_test(NAME ${bench}_help COMMAND ${bench} --help)
  add_test(NAME ${bench}_unknown_option COMMAND ${bench} --no-such-option 1)
  set_tests_properties(${bench}_help PROPERTIES LABELS fast TIMEOUT 60 PASS_REGULAR_EXPRESSION "usage: ${bench}"
                       ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
  set_tests_properties(${bench}_unknown_option PROPERTIES LABELS fast TIMEOUT 60
                       PASS_REGULAR_EXPRESSION "${bench}: unknown option --no-such-option" ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
endforeach()
