# The engine: no Qt, only Eigen and HDF5, so that it runs and is tested without a display.
add_library(pillar_engine STATIC
  src/params.cpp
  src/param_info.cpp
  src/packing_system.cpp
  src/packing_generate.cpp
  src/pair_list.cpp
  src/pooled_run.cpp
  src/run_gaps.cpp
  src/thread_pool.cpp
  src/thread_split.cpp
  src/contact_forces.cpp
  src/substrate.cpp
  src/sleep.cpp
  src/world_step.cpp
  src/world.cpp
  src/watchdog.cpp
  src/h5_file.cpp
  src/file_lock.cpp
  src/trajectory_writer.cpp
  src/trajectory_replacement.cpp
  src/trajectory_reader.cpp
  src/packing_file.cpp
  src/preset.cpp
  src/analysis_file.cpp
  src/export_lammps.cpp
  src/export_h5md3d.cpp
  src/measure_basic.cpp
  src/measure_affine.cpp
  src/measure_forces.cpp
  src/measure_gr.cpp
  src/measure_profiles.cpp
  src/measure_shear_width.cpp
  src/measure_crossover.cpp
  src/work_precision.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/work_precision_csv.h
)
# The work-precision table (resources/work_precision.csv) is compiled in: the CLI, the app and
# campaigns take their defaults from it wherever they run.
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/work_precision_csv.h
  COMMAND ${CMAKE_COMMAND} -DIN=${PROJECT_SOURCE_DIR}/resources/work_precision.csv
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/work_precision_csv.h -DNAME=kWorkPrecisionCsv
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/resources/work_precision.csv ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake)
target_include_directories(pillar_engine PUBLIC include PRIVATE src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(pillar_engine PUBLIC Eigen3::Eigen PRIVATE hdf5::hdf5 Threads::Threads)
target_compile_definitions(pillar_engine PRIVATE PILLAR_VERSION="${PROJECT_VERSION}")
# sqrt never sees a negative argument in the engine; without errno it compiles to one
# instruction instead of a checked call. Results are unchanged (IEEE sqrt either way).
target_compile_options(pillar_engine PRIVATE -fno-math-errno)
