add_executable(dedstream main.cpp run_command.cpp collide_command.cpp sweep_command.cpp reproduce_command.cpp plot_command.cpp
                         calibrate_command.cpp
                         interrupt.cpp progress_bar.cpp number_options.cpp mpi_sweep.cpp
                         mpi_slabs.cpp huge_page_restart.cpp)
target_link_libraries(dedstream PRIVATE dedstream_lib CLI11::CLI11)
# Start-up (top CMakeLists.txt, DEDSTREAM_STATIC_RUNTIME): libstdc++ and GCC's OpenMP runtime linked statically;
# libgomp.a comes before the library's libgomp.so on the link line, which --as-needed then leaves out. Not under
# sanitizers (their runtimes expect the shared libstdc++).
if(DEDSTREAM_STATIC_RUNTIME AND NOT DEDSTREAM_SANITIZE AND NOT DEDSTREAM_BUILD_FUZZERS)
  target_link_options(dedstream PRIVATE -static-libstdc++ LINKER:--as-needed)
  if(DEDSTREAM_HAVE_OPENMP AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libgomp.a OUTPUT_VARIABLE dedstream_libgomp_a
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(IS_ABSOLUTE "${dedstream_libgomp_a}")
      target_link_libraries(dedstream PRIVATE ${dedstream_libgomp_a})
    endif()
  endif()
endif()
dedstream_defaults(dedstream)
dedstream_link_time_optimised(dedstream)
if(DEDSTREAM_PCH)
  target_precompile_headers(dedstream PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp>
                            ${PROJECT_SOURCE_DIR}/src/dedstream/io/toml.hpp <fmt/format.h>)
endif()
# The executable lands at build/dedstream (the interface other tools rely on).
set_target_properties(dedstream PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# reproduce and plot run the figure package (python/dedstream) from the source tree, with the paper's values.
target_compile_definitions(dedstream PRIVATE DEDSTREAM_PYTHON_DIR="${PROJECT_SOURCE_DIR}/python"
                                             DEDSTREAM_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/data/paper_reference")
# mpirun -n N dedstream sweep: the MPI transport is a plugin (mpi_transport.hpp: libdedstream_mpi.so, linked with
# libmpi), built when MPI was found (top CMakeLists.txt) and loaded only under an MPI launcher; dedstream itself
# never links MPI.
if(DEDSTREAM_HAVE_MPI)
  add_library(dedstream_mpi MODULE mpi_plugin.cpp)
  target_link_libraries(dedstream_mpi PRIVATE dedstream_lib MPI::MPI_C)
  target_compile_definitions(dedstream_mpi PRIVATE OMPI_SKIP_MPICXX)
  dedstream_plugin(dedstream_mpi)
  target_compile_definitions(dedstream PRIVATE DEDSTREAM_HAVE_MPI)
  add_dependencies(dedstream dedstream_mpi)
endif()
# The plugins are built with the program (scripts/check-deb.sh builds the target dedstream and packages them).
if(DEDSTREAM_HAVE_VTK)
  add_dependencies(dedstream dedstream_vtk)
  target_compile_definitions(dedstream PRIVATE DEDSTREAM_HAVE_VTK)
endif()
