# The magchain program: command wiring, scenario loading, output files.
add_library(magchain_app STATIC
  scenario/scenario_loader.cpp commands/cmd_run.cpp commands/cmd_theory.cpp commands/cmd_sweep.cpp commands/cmd_keys.cpp record/run_output.cpp pipeline/progress.cpp pipeline/frame_pipeline.cpp pipeline/stream_pipeline.cpp scenario/view_overrides.cpp commands/cmd_play.cpp play/vtk_export.cpp resume/checkpoint_file.cpp resume/simulation_source.cpp resume/run_resume.cpp pipeline/engine_session.cpp pipeline/render_worker.cpp commands/cmd_step.cpp report/frequency_charts.cpp resume/resume_frames.cpp play/stream_view.cpp commands/cmd_serve.cpp)
magchain_precompile(magchain_app <fmt/core.h>)
find_package(ZLIB REQUIRED)  # CRC-32 of checkpoint files
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)  # magchain serve
target_include_directories(magchain_app PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(magchain_app PRIVATE MAGCHAIN_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
target_link_libraries(magchain_app PUBLIC magchain_engine magchain_render tomlplusplus::tomlplusplus fmt::fmt
  nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads PRIVATE ZLIB::ZLIB PkgConfig::HTTPLIB magchain_warnings)

add_executable(magchain main.cpp)
target_link_libraries(magchain PRIVATE magchain_app magchain_warnings)
