#include "run/recorder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <pwd.h>
#include <unistd.h>

#include <cstdlib>

#include "run/defect_marks.hpp"
#include "run/frame_channels.hpp"
#include "run/setup.hpp"
#include "version.hpp"

namespace bearingsim::app {

namespace {

// Who ran the program: H5MD's author (docs/output.md, "H5MD"); the login name, as nothing
// else names a person.
std::string author_name() {
  if (const char* user = std::getenv("USER"); user != nullptr && *user != '\0') return user;
  if (const passwd* pw = ::getpwuid(::getuid()); pw != nullptr && pw->pw_name != nullptr)
    return pw->pw_name;
  return "unknown";
}

// H5MD 1.1's required /h5md group (docs/output.md, "H5MD").
void write_h5md_metadata(output::H5File& file) {
  file.create_group("/h5md");
  file.set_attribute("/h5md", "version", std::vector<std::int64_t>{1, 1});
  file.create_group("/h5md/author");
  file.set_attribute("/h5md/author", "name", author_name());
  file.create_group("/h5md/creator");
  file.set_attribute("/h5md/creator", "name", "bearingsim");
  file.set_attribute("/h5md/creator", "version", build_info().version);
}

}  // namespace

Recorder::Recorder(const std::filesystem::path& path, const Scene& scene, const RunPlan& plan,
                   mechanics::BearingModel& model, double frame_interval_s,
                   const Provenance& provenance, const AppliedDefects& defects)
    : path_(path),
      file_(output::H5File::create(path)),
      frame_options_{std::size_t(plan.output.flush_frames), 0},
      sample_options_{std::size_t(std::max(64, plan.output.flush_frames)), 0},
      frame_interval_s_(frame_interval_s) {
  write_static_layout(scene, plan, model, provenance);
  add_standard_channels(plan, model);
  write_defect_marks(plan, defects, model);
}

// Scenes with defects: each part's `defect` flags (static, int64; docs/output.md "Defects"),
// also as an attribute of the part in results.xdmf.
void Recorder::write_defect_marks(const RunPlan& plan, const AppliedDefects& defects,
                                  const mechanics::BearingModel& model) {
  if (plan.defects.empty()) return;
  const DefectMarks marks = mark_defects(plan, defects, model);
  defects_summary_ = marks.summary;
  const std::vector<std::pair<std::string, const std::vector<std::int64_t>*>> parts = {
      {"outer_ring", &marks.rings[mechanics::outer_race]},
      {"inner_ring", &marks.rings[mechanics::inner_race]},
      {"housing", &marks.housing},
      {"balls", &marks.balls}};
  for (const auto& [name, values] : parts) {
    if (values->empty()) continue;
    const std::string dataset = "/particles/" + name + "/defect";
    file_.write_dataset(dataset, std::span<const std::int64_t>(*values), {values->size()});
    file_.set_attribute(dataset, "flags",
                        "bits: 1 recessed by a race spall, 2 beside a spall's pit (touched a "
                        "removed particle), 4 a crack's face (an end of a cut bond), 8 a ball "
                        "with a flat; 0 sound");
    for (output::XdmfPart& part : xdmf_parts_)
      if (part.name == name && !part.frame_rows)
        part.fields.push_back({"defect", dataset, 1, 0, true, true});
  }
}

void Recorder::write_static_layout(const Scene& scene, const RunPlan& plan,
                                   const mechanics::BearingModel& model,
                                   const Provenance& provenance) {
  file_.set_attribute("/", "status", "running");
  file_.set_attribute("/", "program", "bearingsim");
  write_provenance_attributes(file_, provenance);
  file_.set_attribute("/", "scene", scene.effective_toml());
  file_.set_attribute("/", "scene_origin", scene.origin());
  file_.set_attribute("/", "dt_s", plan.dt);
  file_.set_attribute("/", "balls", model.balls());
  write_h5md_metadata(file_);
  const bool moving_rings = model.particle_fields() != nullptr;
  for (int race : {mechanics::outer_race, mechanics::inner_race}) {
    const std::string group =
        race == mechanics::outer_race ? "/particles/outer_ring" : "/particles/inner_ring";
    write_particles(file_, group, model.ring_packing(race));
    write_h5md_box(file_, group);
    // Rigid rings: their as-built particles in every frame of the XDMF; the inner ring's in
    // the shaft's frame (its rotation shows in the shaft's and the balls' points).
    // With output.inner_ring_frames the inner ring's part is RigidInnerRingChannel's.
    const bool turning_inner = race == mechanics::inner_race && plan.output.inner_ring_frames;
    if (!moving_rings && !turning_inner)
      add_xdmf_part(point_part(file_, group, model.ring_packing(race).size(), std::nullopt, true));
    file_.set_attribute(
        group, "frame",
        race == mechanics::outer_race
            ? (moving_rings ? "world (as built; current_position per frame)" : "world (fixed)")
            : (turning_inner ? "shaft: world = shaft position + R(shaft angle)·local "
                               "(current_position per frame)"
                             : "shaft: world = shaft position + R(shaft angle)·local"));
  }
  if (const auto* fields = model.particle_fields()) {
    const auto& housing = fields->part_packing(mechanics::part_housing);
    if (housing.size() > 0) {
      write_particles(file_, "/particles/housing", housing);
      write_h5md_box(file_, "/particles/housing");
      file_.set_attribute("/particles/housing", "frame",
                          "world (as built; current_position per frame)");
    }
  }
}

void Recorder::add_standard_channels(const RunPlan& plan, mechanics::BearingModel& model) {
  if (model.particle_fields())
    for (int part :
         {mechanics::part_outer_ring, mechanics::part_inner_ring, mechanics::part_housing})
      if (model.particle_fields()->part_size(part) > 0)
        add_frame_channel(std::make_unique<PartFieldsChannel>(*this, model, part));
  if (!model.particle_fields() && plan.output.inner_ring_frames)
    add_frame_channel(std::make_unique<RigidInnerRingChannel>(*this, model));
  add_frame_channel(std::make_unique<RollingElementsChannel>(*this, plan.bearing.geometry));
  add_frame_channel(std::make_unique<BallLoadChannel>(*this, model.balls()));
  add_frame_channel(std::make_unique<ShaftChannel>(*this, plan.bearing.geometry));
  if (plan.electrical.enabled) {
    add_sample_channel(std::make_unique<ResistanceChannel>(*this, plan, model.balls()));
    if (plan.electrical.lubricated)
      add_sample_channel(std::make_unique<FilmChannel>(*this, plan, model.balls()));
  }
  if (plan.bearing.effects.record_micro_contacts)
    add_frame_channel(std::make_unique<MicroContactChannel>(*this));
}

output::TimeSeries Recorder::frame_series(const std::string& group, const output::Shape& shape,
                                          output::DType dtype) {
  return file_.create_time_series(group, shape, dtype, frame_options_);
}

output::TimeSeries Recorder::sample_series(const std::string& group, const output::Shape& shape,
                                           output::DType dtype) {
  return file_.create_time_series(group, shape, dtype, sample_options_);
}

void Recorder::add_frame_channel(std::unique_ptr<FrameChannel> channel) {
  frame_channels_.push_back(std::move(channel));
}

void Recorder::add_sample_channel(std::unique_ptr<SampleChannel> channel) {
  sample_channels_.push_back(std::move(channel));
}

void Recorder::write_frame(long long step, mechanics::BearingModel& model) {
  last_frame_step_ = step;
  const double t = model.time();
  for (auto& channel : frame_channels_) channel->append(step, t, model);
  frame_times_.push_back(t);
  // A flush point (docs/output.md): the file on disk now holds every frame so far.
  if (frame_times_.size() % frame_options_.chunk_frames == 0) file_.flush();
}

void Recorder::write_sample(long long step, double t, const coupling::ElectricalSample& sample) {
  for (auto& channel : sample_channels_) channel->append(step, t, sample);
}

nlohmann::json Recorder::finish(const std::string& status, const std::string& error) {
  // Ragged XDMF parts (the micro-contacts): their connectivity, 0..(largest frame − 1).
  for (auto part = xdmf_parts_.begin(); part != xdmf_parts_.end();) {
    if (!part->frame_rows) {
      ++part;
      continue;
    }
    std::size_t largest = 0;
    for (const auto& rows : *part->frame_rows) largest = std::max(largest, rows[1]);
    if (largest == 0) {
      part = xdmf_parts_.erase(part);
      continue;
    }
    std::vector<std::int64_t> index(largest);
    for (std::size_t i = 0; i < largest; ++i) index[i] = std::int64_t(i);
    file_.write_dataset(part->vertex_dataset, std::span<const std::int64_t>(index), {largest});
    part->particles = largest;
    ++part;
  }
  file_.set_attribute("/", "status", status);
  if (!error.empty()) file_.set_attribute("/", "error", error);
  file_.close();
  nlohmann::json section = {{"results", path_.filename().string()},
                            {"frames", frame_times_.size()},
                            {"frame_interval_s", frame_interval_s_}};
  if (!xdmf_parts_.empty() && !frame_times_.empty()) {
    // ParaView: File > Open results.xdmf (the particles with their fields over time).
    const auto xdmf = path_.parent_path() / (path_.stem().string() + ".xdmf");
    output::write_particles_xdmf(xdmf, path_.filename().string(), xdmf_parts_, frame_times_);
    section["xdmf"] = xdmf.filename().string();
  }
  return section;
}

}  // namespace bearingsim::app
