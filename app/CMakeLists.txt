# The command-line front end (no Qt): run, resume, pack.
add_executable(pillarlab-cli
  cli/main.cpp
  cli/cli_args.cpp
  cli/progress_bar.cpp
  cli/run_command.cpp
  cli/stress_table.cpp
  cli/analyze_command.cpp
  cli/export_command.cpp
)
target_include_directories(pillarlab-cli PRIVATE cli)
target_link_libraries(pillarlab-cli PRIVATE pillar_engine)
