# Discrete-element mechanics: packings, contact law, integrators, the bearing model.
set(mech_deps Eigen3::Eigen bearingsim::support)
if(OpenMP_CXX_FOUND)
  list(APPEND mech_deps OpenMP::OpenMP_CXX)
endif()
# SUNDIALS is private: only kinsol_solver.cpp and cvode_solver.cpp see its headers.
bearingsim_add_library(mechanics PUBLIC ${mech_deps}
  PRIVATE SUNDIALS::kinsol SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
# No errno from the math functions (nothing reads it): sqrt then has no error branch, and
# the hot loops over bonds and contacts vectorise. Results are unchanged (sqrt is exact).
# No contraction of a·b + c into one FMA (GCC's default for C++ contracts wherever the
# target has FMA, as the AVX-512 clones of the bonded body's kernels do): every clone and
# every -march then rounds alike, so results do not depend on the CPU.
target_compile_options(bearingsim_mechanics PRIVATE -fno-math-errno -ffp-contract=off)
