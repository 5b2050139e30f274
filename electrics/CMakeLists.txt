# Electrical networks and their solver backends (native MNA, ngspice in-process and batch).
bearingsim_add_library(electrics PUBLIC Eigen3::Eigen PRIVATE PkgConfig::NGSPICE Threads::Threads ${CMAKE_DL_LIBS})
