# libFuzzer harnesses, one per untrusted input (docs/testing.md, *Fuzzing*):
#   fuzz_scenario_loader  scenario TOML text + --set pairs
#   fuzz_state_stream     state stream files (header, frames, index, footer; seek, decode)
#   fuzz_checkpoint_file  checkpoint files (container, scenario, engine blob)
#   fuzz_step_command     `magchain step` command lines
#   fuzz_serve_http       `magchain serve`'s HTTP handling, raw request bytes
#   fuzz_live_input       `magchain live`'s /input?token=T&e=BATCH, through the route and the
#                         panel's ImGui frames (no renderer)
# With -DMAGCHAIN_FUZZ=ON (clang only; scripts/fuzz.sh configures build-fuzz) they are
# libFuzzer programs, each linking only what its input reaches: the engine and the small
# libraries below, not the renderer nor the rest of the program. In the ordinary build
# (gcc) each harness is linked instead with replay_main.cpp and replays its corpus,
# tests/fuzz/corpus/<harness>/ (seeds and regression files), as a ctest test.
set(MAGCHAIN_FUZZ_HARNESSES fuzz_scenario_loader fuzz_state_stream fuzz_checkpoint_file fuzz_step_command
  fuzz_serve_http fuzz_live_input)
set(MAGCHAIN_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI_FUZZ REQUIRED IMPORTED_TARGET imgui)  # fuzz_live_input: the live panel

if(MAGCHAIN_FUZZ)
  set(src ${PROJECT_SOURCE_DIR})
  # The scenario loader with the render keys' table (and no renderer) and step's parser.
  add_library(magchain_fuzz_scenario STATIC
    ${src}/app/scenario/scenario_loader.cpp ${src}/app/scenario/toml_depth_guard.cpp
    ${src}/app/scenario/view_overrides.cpp ${src}/app/commands/step_command.cpp
    ${src}/render/render_settings.cpp ${src}/render/colormap.cpp ${src}/render/data_dir.cpp)
  target_include_directories(magchain_fuzz_scenario PUBLIC ${src})
  target_link_libraries(magchain_fuzz_scenario PUBLIC magchain_engine tomlplusplus::tomlplusplus fmt::fmt
    nlohmann_json::nlohmann_json PRIVATE magchain_warnings)
  add_library(magchain_fuzz_checkpoint STATIC ${src}/app/resume/checkpoint_file.cpp)
  target_link_libraries(magchain_fuzz_checkpoint PUBLIC magchain_fuzz_scenario ZLIB::ZLIB PRIVATE magchain_warnings)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(HTTPLIB_FUZZ REQUIRED IMPORTED_TARGET cpp-httplib)
  add_library(magchain_fuzz_serve STATIC ${src}/app/serve/guarded_http_server.cpp ${src}/app/serve/live_view_routes.cpp)
  target_include_directories(magchain_fuzz_serve PUBLIC ${src})
  target_link_libraries(magchain_fuzz_serve PUBLIC PkgConfig::HTTPLIB_FUZZ nlohmann_json::nlohmann_json
    PRIVATE magchain_warnings)
  # The live input route, its checks and the control panel (Dear ImGui without a backend).
  add_library(magchain_fuzz_live STATIC ${src}/app/live/live_input.cpp ${src}/app/live/live_input_route.cpp
    ${src}/app/live/live_panel.cpp)
  target_link_libraries(magchain_fuzz_live PUBLIC magchain_fuzz_serve magchain_fuzz_scenario PkgConfig::IMGUI_FUZZ
    PRIVATE magchain_warnings)

  set(fuzz_scenario_loader_libs magchain_fuzz_scenario)
  set(fuzz_state_stream_libs magchain_engine)
  set(fuzz_checkpoint_file_libs magchain_fuzz_checkpoint)
  set(fuzz_step_command_libs magchain_fuzz_scenario)
  set(fuzz_serve_http_libs magchain_fuzz_serve)
  set(fuzz_live_input_libs magchain_fuzz_live)
  foreach(h ${MAGCHAIN_FUZZ_HARNESSES})
    add_executable(${h} ${h}.cpp)
    target_link_libraries(${h} PRIVATE ${${h}_libs} magchain_warnings)
    target_link_options(${h} PRIVATE -fsanitize=fuzzer)
  endforeach()
  add_custom_target(magchain_fuzzers DEPENDS ${MAGCHAIN_FUZZ_HARNESSES})
else()
  foreach(h ${MAGCHAIN_FUZZ_HARNESSES})
    add_executable(${h}_replay ${h}.cpp replay_main.cpp)
    target_link_libraries(${h}_replay PRIVATE magchain_app ZLIB::ZLIB PkgConfig::HTTPLIB_TESTS PkgConfig::IMGUI_FUZZ
      magchain_warnings)
    add_test(NAME Fuzz.${h}_ReplaysItsCorpus COMMAND ${h}_replay ${MAGCHAIN_FUZZ_CORPUS}/${h})
    list(APPEND MAGCHAIN_FUZZ_REPLAYS ${h}_replay)
  endforeach()
  set(MAGCHAIN_FUZZ_REPLAYS ${MAGCHAIN_FUZZ_REPLAYS} PARENT_SCOPE)
endif()
