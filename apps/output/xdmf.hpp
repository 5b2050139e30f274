// XDMF (version 3) descriptions of particle data held in the run's HDF5 file, so that
// ParaView (or VisIt) opens the particles with their fields over time: a plain XML text
// file beside results.h5 that points into it. Each output time is a spatial collection of
// one point cloud (Polyvertex) per part, its geometry and fields read as hyperslabs of
// the frame-first time series (in libXdmf3's form, which ParaView's default readers read).
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace bearingsim::output {

struct XdmfScalar {
  std::string name;          // attribute name in ParaView
  std::string dataset;       // HDF5 dataset: (frames, N) or (frames, N, components)
  int components = 1;        // of the dataset's last axis (1: a (frames, N) dataset)
  int component = 0;         // which one this attribute reads
  bool static_data = false;  // a (N) dataset, the same in every frame (e.g. `defect`)
  bool integer = false;      // int64 values (else float64)
};

struct XdmfPart {
  std::string name;
  std::size_t particles = 0;
  std::string position_dataset;  // (frames, N, 2) world positions [m]; (N, 2) when static
  bool static_geometry = false;  // the same positions in every frame (rigid rings)
  std::string radius_dataset;    // (N) [m], constant; empty: no radius
  std::string vertex_dataset;    // (N) int64 0..N−1: the point cloud's connectivity
  std::vector<XdmfScalar> fields;
  // A table of rows (the micro-contacts): frame k's points are rows [offset, offset + count)
  // of position_dataset (rows, 2) and of each field's (a (rows) dataset); a frame without
  // rows leaves the part out. vertex_dataset then holds 0..(largest count − 1).
  std::shared_ptr<const std::vector<std::array<std::size_t, 2>>> frame_rows;
};

// `h5_name` is the HDF5 file's name as seen from the XDMF file's folder. Writes to a
// temporary file and renames it (a reader never sees half a file).
void write_particles_xdmf(const std::filesystem::path& path, const std::string& h5_name,
                          const std::vector<XdmfPart>& parts, const std::vector<double>& times);

}  // namespace bearingsim::output
