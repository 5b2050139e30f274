// Dense polydisperse disk packings (Lubachevsky–Stillinger), the material of the rings
// and housing. A packing is expensive to make, so it is cached by geometry and seed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace bearingsim::mechanics {

// A region to fill: an annulus (rings, housing) or a rectangle (calibration specimens).
struct PackingRegion {
  enum class Shape { annulus, rectangle };
  Shape shape = Shape::annulus;
  double inner_radius = 0.0;  // annulus: inner wall radius [m], centred on the origin
  double outer_radius = 0.0;  // annulus: outer wall radius [m]
  double width = 0.0;         // rectangle: [0, width] x [0, height] [m]
  double height = 0.0;
  double area() const;
};

struct PackingSpec {
  PackingRegion region;
  int particle_count = 0;         // number of disks to place
  double polydispersity = 0.3;    // radii drawn uniformly in [1-p, 1+p] x mean (relative)
  double target_fraction = 0.865; // stop growing at this area fraction (or at jamming)
  std::uint64_t seed = 1;
  // A stable text key of every field: the cache file name is derived from it.
  std::string cache_key() const;
};

// Structure of arrays: the DEM loop reads these directly.
struct Packing {
  std::vector<double> x, y, radius;  // [m]
  double fraction = 0.0;              // area fraction reached
  std::size_t size() const { return x.size(); }
};

struct PackingStats {
  double fraction = 0.0;             // sum of disk areas / region area
  double mean_radius = 0.0;          // [m]
  double mean_coordination = 0.0;    // contacts per particle (gap below tolerance)
  double fabric_anisotropy = 0.0;    // deviator norm of the fabric tensor, 0 = isotropic
  double max_overlap_ratio = 0.0;    // largest overlap / smaller radius (should be ~0)
  std::size_t contacts = 0;
};

// Lubachevsky–Stillinger: event-driven growth of disks inside the region's walls.
Packing generate_packing(const PackingSpec& spec);

// generate_packing, but read from / written to `cache_dir` (created if missing) under a
// file named from spec.cache_key(). An unreadable or corrupt cache file is regenerated.
Packing load_or_generate_packing(const PackingSpec& spec, const std::filesystem::path& cache_dir);

// contact_tolerance: two disks count as touching when their gap < tolerance x mean radius.
PackingStats analyse_packing(const Packing& packing, const PackingRegion& region,
                             double contact_tolerance = 1e-3);

// The default cache folder: $BEARINGSIM_CACHE, else $XDG_CACHE_HOME/bearingsim/packings,
// else $HOME/.cache/bearingsim/packings.
std::filesystem::path default_packing_cache_dir();

}  // namespace bearingsim::mechanics
