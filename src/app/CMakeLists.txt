add_executable(hfpc main.cpp model_check.cpp)
target_link_libraries(hfpc PRIVATE hfpc_model CLI11::CLI11 hfpc_warnings)
set_target_properties(hfpc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(hfpc PRIVATE HFPC_DEFAULT_URDF="${HFPC_SOURCE_DIR}/models/lwr4plus.urdf")
