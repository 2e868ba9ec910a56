# SPDX-License-Identifier: Apache-2.0
add_library(hfpc_task phase.cpp phase_plan.cpp task_step.cpp approach_path.cpp contact_task.cpp contact_task_config.cpp contact_task_steps.cpp
            calibration_task.cpp supervisor.cpp)
target_include_directories(hfpc_task PUBLIC $<BUILD_INTERFACE:${HFPC_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include>)
target_link_libraries(hfpc_task PUBLIC hfpc_control hfpc_sensing hfpc_model PRIVATE hfpc_strict_warnings)
