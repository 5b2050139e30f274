# The application layer: scenes (TOML), output (HDF5, JSON), the run driver and the CLI.
# Only wiring lives here; physics lives in mechanics/, electrics/ and coupling/.
set(default_scene ${PROJECT_SOURCE_DIR}/data/scenes/default.toml)
set(embedded_header ${CMAKE_CURRENT_BINARY_DIR}/generated/bearingsim/embedded_scene.hpp)
add_custom_command(
  OUTPUT ${embedded_header}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${default_scene} -DOUTPUT=${embedded_header}
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${default_scene} ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  COMMENT "Embedding the default scene")
add_custom_target(bearingsim_embedded_scene DEPENDS ${embedded_header})

bearingsim_add_library(app EXCLUDE "/main\\.cpp$"
  PUBLIC bearingsim::coupling bearingsim::diagnosis tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
         hdf5::hdf5 Threads::Threads)
add_dependencies(bearingsim_app bearingsim_embedded_scene)
if(MPI_C_FOUND)
  target_link_libraries(bearingsim_app PRIVATE MPI::MPI_C)
  # The C API only (Open MPI would otherwise pull in its deprecated C++ bindings).
  target_compile_definitions(bearingsim_app PRIVATE BEARINGSIM_HAVE_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
endif()
target_include_directories(bearingsim_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(BEARINGSIM_PYTHON "/usr/bin/python3" CACHE FILEPATH
    "Python with matplotlib and h5py for `bearingsim report` (BEARINGSIM_PYTHON overrides at run time)")
target_compile_definitions(bearingsim_app PUBLIC BEARINGSIM_DATA_DIR="${BEARINGSIM_DATA_DIR}"
  BEARINGSIM_PYTHON="${BEARINGSIM_PYTHON}"
  BEARINGSIM_REPORT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/report/bearingsim_report.py")

add_executable(bearingsim main.cpp)
target_link_libraries(bearingsim PRIVATE bearingsim::app CLI11::CLI11)

# The version, git commit, build type and compiler (`bearingsim --version`, provenance in
# every results folder), refreshed at every build. Outside a git work tree (a tarball) the
# commit is the one `git archive` wrote into cmake/git-commit.txt, or BEARINGSIM_GIT_COMMIT.
set(BEARINGSIM_GIT_COMMIT "" CACHE STRING
    "The git commit --version names when the sources are not a git work tree (empty: found)")
set(version_source ${CMAKE_CURRENT_BINARY_DIR}/generated/version_info.cpp)
add_custom_target(bearingsim_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${version_source}
          -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          -DGIT_COMMIT=${BEARINGSIM_GIT_COMMIT}
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          -P ${PROJECT_SOURCE_DIR}/cmake/WriteVersion.cmake
  BYPRODUCTS ${version_source} COMMENT "Version and git commit")
target_sources(bearingsim_app PRIVATE ${version_source})
add_dependencies(bearingsim_app bearingsim_version)
