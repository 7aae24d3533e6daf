# Figures for papers (Qt: QCustomPlot plots, QPainter grain maps); shared by the CLI and the GUI.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets PrintSupport)
find_package(QCustomPlotQt6 REQUIRED)
add_library(pillar_report STATIC
  report/colormap.cpp
  report/grain_map.cpp
  report/plot_figure.cpp
)
target_include_directories(pillar_report PUBLIC report)
target_link_libraries(pillar_report PUBLIC pillar_engine Qt6::Gui Qt6::Widgets Qt6::PrintSupport
  QCustomPlotQt6::QCustomPlotQt6)

# The command-line front end: run, resume, pack, analyze, report, export.
add_executable(pillarlab-cli
  cli/main.cpp
  cli/cli_args.cpp
  cli/progress_bar.cpp
  cli/run_command.cpp
  cli/stress_table.cpp
  cli/analyze_command.cpp
  cli/trajectory_index.cpp
  cli/crossover_cloud.cpp
  cli/export_command.cpp
  cli/report_command.cpp
)
target_include_directories(pillarlab-cli PRIVATE cli)
target_link_libraries(pillarlab-cli PRIVATE pillar_engine pillar_report)
