# One GoogleTest binary per library folder; tests mirror the source folders. OpenMP threads
# sleep when idle (OMP_WAIT_POLICY=passive): tests run two at a time on two cores, where
# spinning threads slow each other down many times over.
include(GoogleTest)

# The long cases carry the CTest label `long`: the full-size rings (26,100 particles, or
# the elastic bearing's 36,000), the shipped scenes run whole, and the diagnosis runs
# (2 million steps each: ~20 s in Release, ~7 min under the sanitizers). `ctest` runs everything;
# the dev preset (sanitizers) runs all but them (`ctest --preset dev`, or `-LE long`).
# A gtest filter: suite.name patterns joined by ':'.
set(BEARINGSIM_LONG_TESTS
    "ReferenceResults.*:RigidStatic.*:RigidDynamic.*:ElasticBearing.*:ElasticStatics.*:BondedCalibration.*:DiagnosisRuns.*:Hertz3dParticleCount.*:Hertz3dRolling.*:ConductionConvergence.*")
# Release only (label `release-only`): what the sanitizers themselves change. ASan keeps
# freed memory in quarantine (256 MB), so a resident-memory bound means nothing under it.
# OpenMPI's plugins (dlopen'd, so no name LeakSanitizer could suppress) leak ~120 kB at
# exit in every rank, which aborts the sanitized ranks of the MPI sweep.
set(BEARINGSIM_RELEASE_ONLY_TESTS
    "NgspiceInProcess.LongRunsDoNotGrowMemory:SweepCases.ThreeMpiRanksGiveTheSequentialTable")

function(bearingsim_add_test_suite folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*/*.cpp)
  if(NOT sources)
    return()
  endif()
  set(target test_${folder})
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    BEARINGSIM_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    BEARINGSIM_CLI="$<TARGET_FILE:bearingsim>")
  # Tests share one packing cache in the build tree (packings are made once per geometry).
  # Discovered twice: the long cases (labelled) and the others.
  foreach(kind IN ITEMS long release-only fast)
    if(kind STREQUAL "long")
      set(filter "${BEARINGSIM_LONG_TESTS}")
    elseif(kind STREQUAL "release-only")
      set(filter "${BEARINGSIM_RELEASE_ONLY_TESTS}")
    else()
      set(filter "-${BEARINGSIM_LONG_TESTS}:${BEARINGSIM_RELEASE_ONLY_TESTS}")
    endif()
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 TEST_FILTER "${filter}"
                         PROPERTIES TIMEOUT 600 LABELS ${kind}
                         ENVIRONMENT "BEARINGSIM_CACHE=${CMAKE_BINARY_DIR}/packing-cache"
                         ENVIRONMENT_MODIFICATION "OMP_WAIT_POLICY=set:passive")
  endforeach()
endfunction()

bearingsim_add_test_suite(support bearingsim::support)
bearingsim_add_test_suite(mechanics bearingsim::mechanics)
bearingsim_add_test_suite(electrics bearingsim::electrics)
bearingsim_add_test_suite(coupling bearingsim::coupling)
bearingsim_add_test_suite(diagnosis bearingsim::diagnosis)
bearingsim_add_test_suite(apps bearingsim::app)
if(TARGET test_apps)
  add_dependencies(test_apps bearingsim)
  if(MPI_C_FOUND AND MPIEXEC_EXECUTABLE)  # the sweep over MPI ranks is tested when built
    target_compile_definitions(test_apps PRIVATE BEARINGSIM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
endif()

# The report (Python: matplotlib, h5py) built from real runs of the CLI.
add_test(NAME report.builds_from_runs_sweeps_and_interrupted_runs
         COMMAND ${BEARINGSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/report/test_report.py
                 $<TARGET_FILE:bearingsim> ${PROJECT_SOURCE_DIR}/apps/report/bearingsim_report.py)
set_tests_properties(report.builds_from_runs_sweeps_and_interrupted_runs PROPERTIES TIMEOUT 300
                     ENVIRONMENT "BEARINGSIM_CACHE=${CMAKE_BINARY_DIR}/packing-cache"
                     ENVIRONMENT_MODIFICATION "OMP_WAIT_POLICY=set:passive")

# results.h5 against the H5MD 1.1 specification (docs/output.md, "H5MD"), read with h5py.
# Its own short runs, and every folder output.results_xdmf_reads_back_against_results_h5 wrote
# (a short run of every shipped scene) in build/xdmf-runs.
add_test(NAME output.results_h5_is_h5md_1_1
         COMMAND ${BEARINGSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/output/test_h5md.py
                 $<TARGET_FILE:bearingsim> ${PROJECT_SOURCE_DIR}/data/scenes
                 ${CMAKE_BINARY_DIR}/xdmf-runs)
set_tests_properties(output.results_h5_is_h5md_1_1 PROPERTIES FIXTURES_REQUIRED xdmf_runs)
set_tests_properties(output.results_h5_is_h5md_1_1 PROPERTIES TIMEOUT 300
                     ENVIRONMENT "BEARINGSIM_CACHE=${CMAKE_BINARY_DIR}/packing-cache"
                     ENVIRONMENT_MODIFICATION "OMP_WAIT_POLICY=set:passive")

# Provenance in every folder and a copied folder re-run from its own scene.toml without data/
# (docs/output.md, "Provenance"); results.xdmf read back against results.h5 ("ParaView").
add_test(NAME output.folder_carries_provenance_and_reruns_from_its_scene
         COMMAND ${BEARINGSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/output/test_provenance.py
                 $<TARGET_FILE:bearingsim> ${PROJECT_SOURCE_DIR})
# A short run of every shipped scene into build/xdmf-runs, its results.xdmf read back; then
# every folder there opened by ParaView's own Xdmf3 readers (Debian's python3-paraview, from
# `scripts/install-deps.sh --paraview`, as CI runs it; skipped when it is not installed).
add_test(NAME output.results_xdmf_reads_back_against_results_h5
         COMMAND ${BEARINGSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/output/test_xdmf.py
                 $<TARGET_FILE:bearingsim> ${PROJECT_SOURCE_DIR}/data/scenes
                 ${CMAKE_BINARY_DIR}/xdmf-runs)
add_test(NAME output.results_xdmf_opens_in_paraview
         COMMAND ${BEARINGSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/output/test_paraview.py
                 ${CMAKE_BINARY_DIR}/xdmf-runs)
set_tests_properties(output.folder_carries_provenance_and_reruns_from_its_scene
                     output.results_xdmf_reads_back_against_results_h5
                     output.results_xdmf_opens_in_paraview PROPERTIES TIMEOUT 300
                     ENVIRONMENT "BEARINGSIM_CACHE=${CMAKE_BINARY_DIR}/packing-cache"
                     ENVIRONMENT_MODIFICATION "OMP_WAIT_POLICY=set:passive")
# 16 short runs: seconds in Release, minutes under the dev preset's sanitizers.
set_tests_properties(output.results_xdmf_reads_back_against_results_h5 PROPERTIES
                     FIXTURES_SETUP xdmf_runs TIMEOUT 600)
set_tests_properties(output.results_xdmf_opens_in_paraview PROPERTIES
                     FIXTURES_REQUIRED xdmf_runs SKIP_RETURN_CODE 77)

# The install: `cmake --install` into a scratch prefix, the installed CLI run from elsewhere,
# and a consumer project configured with find_package(bearingsim CONFIG REQUIRED).
add_test(NAME install.prefix_runs_and_exports_the_cmake_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh ${CMAKE_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} "$<$<TARGET_EXISTS:bearingsim_python>:${BEARINGSIM_INSTALL_PYTHONDIR}>")
# Release-only: a consumer of sanitizer-built libraries would need the sanitizers' link
# flags too, so the dev preset leaves this one out (label `install`).
set_tests_properties(install.prefix_runs_and_exports_the_cmake_package PROPERTIES TIMEOUT 600
                     LABELS install
                     ENVIRONMENT "BEARINGSIM_CACHE=${CMAKE_BINARY_DIR}/packing-cache"
                     ENVIRONMENT_MODIFICATION "OMP_WAIT_POLICY=set:passive")

# The Python package (python/, docs/python.md): pytest against the CLI and results.h5.
if(TARGET bearingsim_python)
  add_test(NAME python.package_runs_loads_and_fails_like_the_cli
           COMMAND ${BEARINGSIM_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.package_runs_loads_and_fails_like_the_cli PROPERTIES TIMEOUT 600
                       LABELS fast
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;BEARINGSIM_CLI=$<TARGET_FILE:bearingsim>;BEARINGSIM_CACHE=${CMAKE_BINARY_DIR}/packing-cache"
                       ENVIRONMENT_MODIFICATION "OMP_WAIT_POLICY=set:passive")
endif()
