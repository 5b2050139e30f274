// The standard channels of results.h5 (docs/output.md): what each output frame and each
// electrical sample appends. A channel creates its datasets through the Recorder when it is
// made; append() writes one record.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "run/recorder.hpp"

namespace bearingsim::app {

// A packing's particles as (N, 2) positions and (N) radii under `group`.
void write_particles(output::H5File& file, const std::string& group,
                     const mechanics::Packing& packing);

// H5MD's box of a particle group: dimension 2, boundary ["none", "none"].
void write_h5md_box(output::H5File& file, const std::string& particle_group);

// An XDMF part (ParaView, docs/output.md "ParaView") of `particles` points under `group`:
// writes GROUP/vertex_index (the point cloud's connectivity) and, when `radius` is given,
// GROUP/radius (the same radius for every point). Positions: GROUP/position/value per frame,
// or GROUP/position when `static_geometry`.
output::XdmfPart point_part(output::H5File& file, const std::string& group, std::size_t particles,
                            std::optional<double> radius, bool static_geometry = false);

// /particles/balls/{position,angle,spin}, /particles/cage/angle, /observables/cage_speed.
// Also the cage elements' positions on the pitch circle, the balls' and cage elements'
// radii and vertex indices: the XDMF parts "balls" and "cage" (points for glyphs).
class RollingElementsChannel final : public FrameChannel {
 public:
  RollingElementsChannel(Recorder& recorder, const mechanics::BearingGeometry& geometry);
  void append(long long step, double t, mechanics::BearingModel& model) override;

 private:
  output::TimeSeries position_, angle_, spin_, cage_angle_, cage_position_, cage_speed_;
  double pitch_radius_;
  std::vector<double> xy_;
};

// /observables/ball_psi, ball_load (outer race), ball_load_inner.
class BallLoadChannel final : public FrameChannel {
 public:
  BallLoadChannel(Recorder& recorder, int balls);
  void append(long long step, double t, mechanics::BearingModel& model) override;

 private:
  output::TimeSeries psi_, outer_, inner_;
};

// /observables/shaft (6 columns) and /observables/energy (kinetic, elastic); the shaft as a
// particle too (/particles/shaft: position, angle, the bore radius): the XDMF part "shaft".
class ShaftChannel final : public FrameChannel {
 public:
  ShaftChannel(Recorder& recorder, const mechanics::BearingGeometry& geometry);
  void append(long long step, double t, mechanics::BearingModel& model) override;

 private:
  output::TimeSeries shaft_, energy_, position_, angle_;
};

// /observables/micro_contacts: one row per ball–particle contact and frame.
// Also the XDMF part "micro_contacts": each frame's contacts as points at (x, y) with their
// normal_force (its rows per frame shared with the part; Recorder::finish completes it).
class MicroContactChannel final : public FrameChannel {
 public:
  explicit MicroContactChannel(Recorder& recorder);
  void append(long long step, double t, mechanics::BearingModel& model) override;

 private:
  output::FrameTable table_;
  std::shared_ptr<std::vector<std::array<std::size_t, 2>>> frame_rows_;
  std::size_t rows_ = 0;
};

// Moving particles (mechanics::ParticleFields): per frame a part's world positions, its
// displacements and, with stress, its Love–Weber stress and von Mises value. One frame per
// chunk: a frame is ~0.3 MB a field. Also registers the part for the XDMF description.
class PartFieldsChannel final : public FrameChannel {
 public:
  PartFieldsChannel(Recorder& recorder, mechanics::BearingModel& model, int part);
  void append(long long step, double t, mechanics::BearingModel& model) override;

 private:
  int part_;
  std::optional<output::TimeSeries> position_, displacement_, stress_, von_mises_;
  std::vector<double> xy_, stress_values_, von_mises_values_;
};

// Rigid rings with output.inner_ring_frames: /particles/inner_ring/current_position, the
// inner ring's as-built particles carried by the shaft (world = shaft position + R(shaft
// angle)·local) at every frame, and the XDMF part "inner_ring" drawn from it.
class RigidInnerRingChannel final : public FrameChannel {
 public:
  RigidInnerRingChannel(Recorder& recorder, const mechanics::BearingModel& model);
  void append(long long step, double t, mechanics::BearingModel& model) override;

 private:
  output::TimeSeries position_;
  std::vector<double> xy_;
};

// /observables/resistance, ball_resistance, conducting_balls, open_circuit.
class ResistanceChannel final : public SampleChannel {
 public:
  ResistanceChannel(Recorder& recorder, const RunPlan& plan, int balls);
  void append(long long step, double t, const coupling::ElectricalSample& sample) override;

 private:
  output::TimeSeries resistance_, ball_resistance_, conducting_, open_;
};

// Lubricated contacts: /observables/impedance, capacitance, lambda, regime.
class FilmChannel final : public SampleChannel {
 public:
  FilmChannel(Recorder& recorder, const RunPlan& plan, int balls);
  void append(long long step, double t, const coupling::ElectricalSample& sample) override;

 private:
  output::TimeSeries impedance_, capacitance_, lambda_, regime_;
};

// The HDF5 group of a particle part.
std::string part_group(int part);

}  // namespace bearingsim::app
