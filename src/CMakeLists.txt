# The engine: model, state, cell, neighbour search, interactions, integration (no output code).
add_library(wetgran_engine STATIC
  wetgran/neighbor/cell_list.cpp
  wetgran/neighbor/verlet_list.cpp
  wetgran/neighbor/spatial_order.cpp
  wetgran/interact/pair_split.cpp
  wetgran/interact/batch_virial.cpp
  wetgran/engine/simulation.cpp
  wetgran/engine/packing.cpp
)
target_include_directories(wetgran_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wetgran_engine PUBLIC OpenMP::OpenMP_CXX)

# Observers: read the engine's state, never change it.
file(GLOB measure_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/wetgran/measure/*.cpp)
add_library(wetgran_measure STATIC ${measure_sources})
target_link_libraries(wetgran_measure PUBLIC wetgran_engine)

# Input and output: config, time series, summaries, checkpoints, snapshots.
add_library(wetgran_io STATIC
  wetgran/io/config.cpp
  wetgran/io/binary_file.cpp
  wetgran/io/checkpoint.cpp
  wetgran/io/timeseries.cpp
  wetgran/io/summary.cpp
  wetgran/io/vtk_writer.cpp
  wetgran/io/observer_state.cpp
  wetgran/io/observer_files.cpp
)
target_link_libraries(wetgran_io PUBLIC wetgran_measure tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt)

# The terminal's progress line (its text a pure function, tested).
add_library(wetgran_progress STATIC wetgran/app/progress.cpp)
target_include_directories(wetgran_progress PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wetgran_progress PUBLIC fmt::fmt)

add_executable(wetgran
  wetgran/app/main.cpp
  wetgran/app/run_command.cpp
  wetgran/app/report_command.cpp
  wetgran/app/packing_command.cpp
  wetgran/app/run_driver.cpp
  wetgran/app/sweep_command.cpp
)
target_link_libraries(wetgran PRIVATE wetgran_io wetgran_progress CLI11::CLI11 fmt::fmt Threads::Threads)
set_target_properties(wetgran PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# The sweep launchers find python/ in the source tree when the build directory is elsewhere.
set_source_files_properties(wetgran/app/sweep_command.cpp PROPERTIES
  COMPILE_DEFINITIONS "WETGRAN_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")
