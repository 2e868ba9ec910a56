# SPDX-License-Identifier: Apache-2.0
hfpc_add_test(test_app_sweep SOURCES test_sweep.cpp LIBS hfpc_app_lib)
add_dependencies(test_app_sweep hfpc)
target_compile_definitions(test_app_sweep PRIVATE HFPC_BINARY="$<TARGET_FILE:hfpc>")

hfpc_add_test(test_fuzz_regressions SOURCES test_fuzz_regressions.cpp LIBS hfpc_io)

hfpc_add_test(test_calibrate_command SOURCES test_calibrate_command.cpp LIBS hfpc_sensing nlohmann_json::nlohmann_json)
add_dependencies(test_calibrate_command hfpc)
target_compile_definitions(test_calibrate_command PRIVATE HFPC_BINARY="$<TARGET_FILE:hfpc>")

hfpc_add_test(test_calibration_run SOURCES test_calibration_run.cpp LIBS hfpc_app_lib)

hfpc_add_test(test_task_loop SOURCES test_task_loop.cpp LIBS hfpc_app_lib)
hfpc_add_test(test_sequence_task SOURCES test_sequence_task.cpp LIBS hfpc_app_lib)
hfpc_add_test(test_control_loop SOURCES test_control_loop.cpp LIBS hfpc_app_lib)
hfpc_add_test(test_run_summary SOURCES test_run_summary.cpp test_run_success.cpp test_data_dir.cpp LIBS hfpc_app_lib)

# The version: HFPC_PROJECT_VERSION comes straight from CMake's PROJECT_VERSION, not through the binary.
hfpc_add_test(test_app_version SOURCES test_version.cpp LIBS hfpc_sensing hfpc_model nlohmann_json::nlohmann_json)
add_dependencies(test_app_version hfpc)
target_compile_definitions(test_app_version PRIVATE HFPC_BINARY="$<TARGET_FILE:hfpc>"
                                                    HFPC_PROJECT_VERSION="${PROJECT_VERSION}")
target_compile_definitions(test_app_sweep PRIVATE HFPC_PROJECT_VERSION="${PROJECT_VERSION}")

hfpc_add_test(test_krc_sim SOURCES test_krc_sim.cpp LIBS hfpc_io Threads::Threads)
add_dependencies(test_krc_sim hfpc)
target_compile_definitions(test_krc_sim PRIVATE HFPC_BINARY="$<TARGET_FILE:hfpc>")
# The scenario keys declared once: docs/config.md in sync, the bounds and their one message format.
hfpc_add_test(test_config_reference SOURCES test_config_reference.cpp LIBS hfpc_app_lib)

# The exit-code contract through the binary, and what a run folder says of itself (summary.json's metadata,
# scenario.resolved.yaml, stale outputs cleared, progress off a terminal).
hfpc_add_test(test_exit_codes SOURCES test_exit_codes.cpp LIBS hfpc_app_lib)
add_dependencies(test_exit_codes hfpc)
target_compile_definitions(test_exit_codes PRIVATE HFPC_BINARY="$<TARGET_FILE:hfpc>")
hfpc_add_test(test_run_folder SOURCES test_run_folder.cpp LIBS hfpc_app_lib)
add_dependencies(test_run_folder hfpc)
target_compile_definitions(test_run_folder PRIVATE HFPC_BINARY="$<TARGET_FILE:hfpc>")
# io::FriRobot against a KRC and a Net F/T box played by the test on loopback.
hfpc_add_test(test_fri_robot SOURCES test_fri_robot.cpp LIBS hfpc_app_lib)
# `hfpc run --robot fri://... --ft netft://...` against `hfpc krc-sim` in a second process.
hfpc_add_test(test_fri_run SERIAL SOURCES test_fri_run.cpp LIBS hfpc_app_lib)
add_dependencies(test_fri_run hfpc)
target_compile_definitions(test_fri_run PRIVATE HFPC_BINARY="$<TARGET_FILE:hfpc>")
# Watching a run: `hfpc run --video` and `hfpc replay` through the binary (skipped without ffmpeg, but for the
# check that refuses --video then).
hfpc_add_test(test_video SOURCES test_video.cpp LIBS hfpc_app_lib)
add_dependencies(test_video hfpc)
target_compile_definitions(test_video PRIVATE HFPC_BINARY="$<TARGET_FILE:hfpc>")
# `hfpc view` under Xvfb (skipped, saying why, without GLFW or xvfb-run).
hfpc_add_test(test_view SOURCES test_view.cpp LIBS hfpc_io)
add_dependencies(test_view hfpc)
target_compile_definitions(test_view PRIVATE HFPC_BINARY="$<TARGET_FILE:hfpc>")
# `hfpc calibrate SCENARIO --robot fri://... --ft netft://...` against `hfpc krc-sim` in a second process.
hfpc_add_test(test_fri_calibrate SERIAL SOURCES test_fri_calibrate.cpp LIBS hfpc_app_lib)
add_dependencies(test_fri_calibrate hfpc)
target_compile_definitions(test_fri_calibrate PRIVATE HFPC_BINARY="$<TARGET_FILE:hfpc>")
# `hfpc fri-check` (the first-run checklist's steps) against `hfpc krc-sim` in a second process.
hfpc_add_test(test_fri_check SERIAL SOURCES test_fri_check.cpp LIBS hfpc_app_lib)
add_dependencies(test_fri_check hfpc)
target_compile_definitions(test_fri_check PRIVATE HFPC_BINARY="$<TARGET_FILE:hfpc>")
hfpc_add_test(test_arm_file SOURCES test_arm_file.cpp LIBS hfpc_app_lib)
