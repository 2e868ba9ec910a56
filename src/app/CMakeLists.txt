# SPDX-License-Identifier: Apache-2.0
add_library(hfpc_app_lib scenario.cpp scenario_task.cpp run_scenario.cpp run_prepare.cpp run_verdicts.cpp run_remote.cpp sim_calibration.cpp robot_calibration.cpp calibrate.cpp payload_io.cpp model_check.cpp sweep.cpp sweep_results.cpp sweep_process.cpp
            krc_sim.cpp krc_sim_server.cpp)
target_sources(hfpc_app_lib PRIVATE cli_commands.cpp data_dir.cpp control_loop.cpp run_log.cpp run_outputs.cpp run_success.cpp run_summary.cpp scenario_cycle.cpp tare.cpp fri_link.cpp fri_check.cpp)
# The scenario keys declared once (docs/config.md) and `hfpc config`.
target_sources(hfpc_app_lib PRIVATE arm_file.cpp arm_params.cpp scenario_params.cpp scenario_params_world.cpp scenario_params_task.cpp scenario_params_steps.cpp scenario_params_supervisor.cpp scenario_params_docs.cpp scenario_keys.cpp scenario_checks.cpp config_command.cpp)
target_include_directories(hfpc_app_lib PUBLIC $<BUILD_INTERFACE:${HFPC_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include>)
target_link_libraries(hfpc_app_lib PUBLIC hfpc_task hfpc_sim hfpc_io hfpc_sensing hfpc_control hfpc_model
                      PRIVATE hfpc_strict_warnings)

add_executable(hfpc main.cpp)
target_link_libraries(hfpc PRIVATE hfpc_app_lib CLI11::CLI11 hfpc_strict_warnings)
set_target_properties(hfpc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# Watching a run: its video (hfpc run --video) and hfpc replay.
target_sources(hfpc_app_lib PRIVATE run_video.cpp replay.cpp)
# `hfpc view`, when GLFW was found (root CMakeLists.txt, HFPC_BUILD_VIEWER).
if(TARGET hfpc_sim_viewer)
  target_sources(hfpc PRIVATE view_command.cpp)
  target_link_libraries(hfpc PRIVATE hfpc_sim_viewer)
  target_compile_definitions(hfpc PRIVATE HFPC_HAVE_VIEWER)
endif()
