// `bearingsim report DIR`: the figures and the HTML report of a run or sweep folder, made by
// apps/report/bearingsim_report.py (matplotlib, h5py) from the documented HDF5 layout.
#pragma once

#include <filesystem>

namespace bearingsim::app {

// Runs the report script on dir; returns its exit code (0 written, 1 written with a figure
// missing, 2 not a run folder, 3 Python modules missing). The interpreter is
// $BEARINGSIM_PYTHON, else the one fixed at build time (Debian's /usr/bin/python3, which has
// python3-matplotlib and python3-h5py).
int make_report(const std::filesystem::path& dir, bool quiet);

}  // namespace bearingsim::app
