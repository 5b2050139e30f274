// The run's HDF5 file (results.h5): its layout and the writing of frames and samples.
// What one output frame holds is a list of frame channels, what one electrical sample holds
// a list of sample channels; each channel creates its datasets (through output::H5File's
// API) when it is made and appends one record per event. docs/architecture.md ("Extending
// the run") says how to add one.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "coupling/bearing_circuit.hpp"
#include "mechanics/bearing/bearing_model.hpp"
#include "output/h5file.hpp"
#include "output/xdmf.hpp"
#include "run/provenance.hpp"
#include "scene/scene.hpp"

namespace bearingsim::app {

struct RunPlan;
struct AppliedDefects;

// One recorded quantity of the output frames.
class FrameChannel {
 public:
  virtual ~FrameChannel() = default;
  // The model holds the state of `step` and a recording force evaluation of it.
  virtual void append(long long step, double t, mechanics::BearingModel& model) = 0;
};

// One recorded quantity of the electrical samples.
class SampleChannel {
 public:
  virtual ~SampleChannel() = default;
  virtual void append(long long step, double t, const coupling::ElectricalSample& sample) = 0;
};

class Recorder {
 public:
  // Creates `path` (truncating it) with the run's static layout: root attributes, the rings'
  // as-built particles, and the standard channels the plan asks for. frame_interval_s is the
  // schedule's (for the summary). `scene` is the resolved scene (with_catalogue_values).
  // `defects`: what the packings' spalls moved or removed, for the particles' defect flags.
  Recorder(const std::filesystem::path& path, const Scene& scene, const RunPlan& plan,
           mechanics::BearingModel& model, double frame_interval_s, const Provenance& provenance,
           const AppliedDefects& defects);

  output::H5File& file() { return file_; }
  // The summary's "defects" (what was applied); null for a scene without defects.
  const nlohmann::json& defects_summary() const { return defects_summary_; }
  // A series with the plan's chunking for frames (output.flush_frames) or for samples.
  output::TimeSeries frame_series(const std::string& group, const output::Shape& shape,
                                  output::DType dtype = output::DType::float64);
  output::TimeSeries sample_series(const std::string& group, const output::Shape& shape,
                                   output::DType dtype = output::DType::float64);
  void add_frame_channel(std::unique_ptr<FrameChannel> channel);
  void add_sample_channel(std::unique_ptr<SampleChannel> channel);
  // Particle parts the XDMF description (ParaView) shows; written by finish().
  void add_xdmf_part(output::XdmfPart part) { xdmf_parts_.push_back(std::move(part)); }

  void write_frame(long long step, mechanics::BearingModel& model);
  void write_sample(long long step, double t, const coupling::ElectricalSample& sample);
  long long last_frame_step() const { return last_frame_step_; }

  // Sets the root's status, closes the file and writes results.xdmf beside it (particle
  // parts only). Returns the summary's "output" section.
  nlohmann::json finish(const std::string& status, const std::string& error);

 private:
  void write_static_layout(const Scene& scene, const RunPlan& plan,
                           const mechanics::BearingModel& model, const Provenance& provenance);
  void add_standard_channels(const RunPlan& plan, mechanics::BearingModel& model);
  void write_defect_marks(const RunPlan& plan, const AppliedDefects& defects,
                          const mechanics::BearingModel& model);

  std::filesystem::path path_;
  output::H5File file_;
  output::SeriesOptions frame_options_, sample_options_;
  double frame_interval_s_;
  std::vector<std::unique_ptr<FrameChannel>> frame_channels_;
  std::vector<std::unique_ptr<SampleChannel>> sample_channels_;
  std::vector<output::XdmfPart> xdmf_parts_;
  std::vector<double> frame_times_;
  long long last_frame_step_ = -1;
  nlohmann::json defects_summary_;
};

}  // namespace bearingsim::app
