# Benchmarks: timings live here, never in pass/fail tests. Built on demand
# (`cmake --build build --target benchmarks`), run by the scripts in bench/.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_custom_target(benchmarks)
foreach(src IN LISTS bench_sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} EXCLUDE_FROM_ALL ${src})
  target_link_libraries(${name} PRIVATE bearingsim::app)
  add_dependencies(benchmarks ${name})
endforeach()
