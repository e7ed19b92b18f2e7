# The magchain program. commands/: one file per subcommand; run/: a run's plan (where it
# starts, its folder) and its signals; record/: what a run writes while it goes;
# resume/: starting from a saved state and continuing in place; report/: what a run or a
# command prints and charts at its end, and the movie; pipeline/: the engine, render and
# stream-writer threads; play/: reading a recorded stream back; scenario/: scenario
# files, --set and the view options; serve/: the HTTP side of `magchain serve`; live/: the
# browser session of `magchain live` (input events, the Dear ImGui panel, frames, routes).
add_library(magchain_app STATIC
  commands/cmd_run.cpp commands/cmd_play.cpp commands/cmd_serve.cpp commands/cmd_step.cpp
  commands/cmd_sweep.cpp commands/cmd_theory.cpp commands/cmd_keys.cpp commands/step_command.cpp
  commands/cmd_chart.cpp commands/cmd_live.cpp commands/cmd_live_playback.cpp
  live/live_input.cpp live/live_input_route.cpp live/live_panel.cpp live/live_frames.cpp live/live_session.cpp
  live/live_routes.cpp live/live_page.cpp live/jpeg_frame.cpp
  live/playback_panel.cpp live/playback_session.cpp live/live_serving.cpp
  run/run_plan.cpp run/output_folder.cpp run/interrupt.cpp
  record/run_output.cpp record/run_recorder.cpp
  resume/simulation_source.cpp resume/checkpoint_file.cpp resume/run_resume.cpp resume/resume_frames.cpp
  resume/in_place_resume.cpp
  report/run_report.cpp report/movie.cpp report/frequency_charts.cpp
  pipeline/engine_session.cpp pipeline/frame_pipeline.cpp pipeline/stream_pipeline.cpp
  pipeline/render_worker.cpp pipeline/progress.cpp
  play/stream_view.cpp play/vtk_export.cpp play/stream_info.cpp play/frame_selection.cpp play/stream_player.cpp
  serve/guarded_http_server.cpp serve/live_view_routes.cpp
  scenario/scenario_loader.cpp scenario/view_overrides.cpp scenario/toml_depth_guard.cpp
  sweep/sweep_trial.cpp sweep/sweep_record.cpp sweep/sweep_runner.cpp sweep/sweep_mpi.cpp)
magchain_precompile(magchain_app <fmt/core.h>)
find_package(ZLIB REQUIRED)  # CRC-32 of checkpoint files
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)  # magchain serve
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)  # magchain live's frames
pkg_check_modules(IMGUI_APP REQUIRED IMPORTED_TARGET imgui)  # magchain live's panel
target_include_directories(magchain_app SYSTEM PRIVATE ${IMGUI_APP_INCLUDE_DIRS})
target_include_directories(magchain_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(magchain_app PUBLIC magchain_engine magchain_render tomlplusplus::tomlplusplus fmt::fmt
  nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads PRIVATE ZLIB::ZLIB PkgConfig::HTTPLIB
  PkgConfig::TURBOJPEG PkgConfig::IMGUI_APP magchain_warnings)

if(MAGCHAIN_HAVE_MPI)  # the top-level CMakeLists.txt: option MAGCHAIN_MPI
  target_link_libraries(magchain_app PRIVATE MPI::MPI_CXX)
  target_compile_definitions(magchain_app PRIVATE MAGCHAIN_HAVE_MPI=1)
endif()

add_executable(magchain main.cpp)
target_link_libraries(magchain PRIVATE magchain_app magchain_warnings)
