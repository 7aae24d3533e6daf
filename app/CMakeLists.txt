# Figures for papers (Qt: QCustomPlot plots, QPainter grain maps); shared by the CLI and the GUI.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets PrintSupport OpenGL OpenGLWidgets Svg)
find_package(QCustomPlotQt6 REQUIRED)
add_library(pillar_report STATIC
  report/colormap.cpp
  report/grain_map.cpp
  report/plot_figure.cpp
  report/qt_messages.cpp
)
target_include_directories(pillar_report PUBLIC report)
target_link_libraries(pillar_report PUBLIC pillar_engine Qt6::Gui Qt6::Widgets Qt6::PrintSupport Qt6::Svg
  QCustomPlotQt6::QCustomPlotQt6)

# The renderer: OpenGL 3.3 core through a function table, OSMesa for headless frames, FFmpeg
# for movies. Shaders from shaders/ are embedded at build time.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
set(PILLAR_SHADERS ${PROJECT_SOURCE_DIR}/shaders/grain.vert ${PROJECT_SOURCE_DIR}/shaders/grain.frag
  ${PROJECT_SOURCE_DIR}/shaders/flat.vert ${PROJECT_SOURCE_DIR}/shaders/flat.frag
  ${PROJECT_SOURCE_DIR}/shaders/grain_points.vert ${PROJECT_SOURCE_DIR}/shaders/grain_points.frag)
set(PILLAR_SHADER_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/shader_sources.h)
string(REPLACE ";" "|" PILLAR_SHADER_LIST "${PILLAR_SHADERS}")  # one shell word
add_custom_command(OUTPUT ${PILLAR_SHADER_HEADER}
  COMMAND ${CMAKE_COMMAND} "-DSHADERS=${PILLAR_SHADER_LIST}" -DOUT=${PILLAR_SHADER_HEADER}
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  VERBATIM
  DEPENDS ${PILLAR_SHADERS} ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  COMMENT "Embedding shaders")
add_library(pillar_render STATIC
  render/gl_api.cpp
  render/grain_renderer.cpp
  render/osmesa_context.cpp
  render/overlay.cpp
  render/scene_builder.cpp
  render/headless_renderer.cpp
  render/mp4_writer.cpp
  ${PILLAR_SHADER_HEADER}
)
target_include_directories(pillar_render PUBLIC render PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(pillar_render PUBLIC pillar_report PkgConfig::OSMESA PkgConfig::FFMPEG)

# Campaigns (sweeps of runs): the file, the cost model and the folder, for the CLI and the app.
add_library(pillar_campaign STATIC
  campaign/campaign_file.cpp
  campaign/campaign_cost.cpp
  campaign/campaign_folder.cpp
)
target_include_directories(pillar_campaign PUBLIC campaign)
target_link_libraries(pillar_campaign PUBLIC pillar_engine)

# The command-line front end: run, resume, pack, analyze, report, render, export, campaign.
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
  cli/render_command.cpp
  cli/run_movie.cpp
  cli/stop_signals.cpp
  cli/output_paths.cpp
  cli/campaign_process.cpp
  cli/campaign_slurm.cpp
  cli/campaign_report.cpp
  cli/campaign_command.cpp
)
target_include_directories(pillarlab-cli PRIVATE cli)
target_link_libraries(pillarlab-cli PRIVATE pillar_engine pillar_campaign pillar_report pillar_render)

# The desktop app: the engine on a worker thread, the GL view, plots, panels.
set(CMAKE_AUTOMOC ON)
add_library(pillar_gui STATIC
  sim/sim_worker.cpp
  sim/work_precision_table.cpp
  ui/affine_local.cpp
  ui/launch_options.cpp
  ui/x_display_probe.cpp
  ui/viewport_widget.cpp
  ui/plot_panel.cpp
  ui/parameter_panel.cpp
  ui/inspector_panel.cpp
  ui/campaign_dialog.cpp
  ui/main_window.cpp
  ${PROJECT_SOURCE_DIR}/resources/resources.qrc
)
set_target_properties(pillar_gui PROPERTIES AUTORCC ON)
target_include_directories(pillar_gui PUBLIC sim ui)
target_link_libraries(pillar_gui PUBLIC pillar_render pillar_campaign Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets)
add_executable(pillarlab main.cpp)
target_link_libraries(pillarlab PRIVATE pillar_gui)
