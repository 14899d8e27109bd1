add_executable(dedstream main.cpp run_command.cpp collide_command.cpp progress_bar.cpp)
target_link_libraries(dedstream PRIVATE dedstream_lib CLI11::CLI11)
# The executable lands at build/dedstream (the interface other tools rely on).
set_target_properties(dedstream PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
