# The magchain program: command wiring, scenario loading, output files.
add_library(magchain_app STATIC
  scenario_loader.cpp cmd_run.cpp cmd_theory.cpp cmd_sweep.cpp cmd_keys.cpp
  run_output.cpp progress.cpp frame_pipeline.cpp stream_pipeline.cpp
  view_overrides.cpp cmd_play.cpp vtk_export.cpp
  checkpoint_file.cpp simulation_source.cpp run_resume.cpp engine_session.cpp render_worker.cpp cmd_step.cpp
  frequency_charts.cpp resume_frames.cpp stream_view.cpp cmd_serve.cpp)
magchain_precompile(magchain_app <fmt/core.h>)
find_package(ZLIB REQUIRED)  # CRC-32 of checkpoint files
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)  # magchain serve
target_include_directories(magchain_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(magchain_app PUBLIC magchain_engine magchain_render tomlplusplus::tomlplusplus fmt::fmt
  nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads PRIVATE ZLIB::ZLIB PkgConfig::HTTPLIB magchain_warnings)

add_executable(magchain main.cpp)
target_link_libraries(magchain PRIVATE magchain_app magchain_warnings)
