#include "run/frame_channels.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <span>

#include "run/setup.hpp"

namespace bearingsim::app {

using output::DType;

namespace {
// H5MD's `unit` attribute (a udunits-style string: "m", "m s-1", "N m") of a time series'
// value, or of a dataset when `path` is one.
void set_unit(output::H5File& file, const std::string& path, const char* unit) {
  file.set_attribute(file.is_dataset(path) ? path : path + "/value", "unit", unit);
}

// Tables whose columns are different quantities cannot carry one `unit`: they carry
// `column_units`, one unit string per column (docs/output.md, "H5MD", the extensions).
void set_column_units(output::H5File& file, const std::string& series,
                      std::vector<std::string> units) {
  file.set_attribute(series + "/value", "column_units", units);
}
}  // namespace

void write_particles(output::H5File& file, const std::string& group,
                     const mechanics::Packing& packing) {
  std::vector<double> xy(2 * packing.size());
  for (std::size_t i = 0; i < packing.size(); ++i) {
    xy[2 * i] = packing.x[i];
    xy[2 * i + 1] = packing.y[i];
  }
  file.write_dataset(group + "/position", xy, {packing.size(), 2});
  file.write_dataset(group + "/radius", packing.radius, {packing.size()});
  set_unit(file, group + "/position", "m");
  set_unit(file, group + "/radius", "m");
}

// Every particle group carries H5MD's box: the model is 2-D and nothing is periodic.
void write_h5md_box(output::H5File& file, const std::string& particle_group) {
  const std::string box = particle_group + "/box";
  file.create_group(box);
  file.set_attribute(box, "dimension", std::int64_t{2});
  file.set_attribute(box, "boundary", std::vector<std::string>{"none", "none"});
}

std::string part_group(int part) {
  return part == mechanics::part_outer_ring   ? "/particles/outer_ring"
         : part == mechanics::part_inner_ring ? "/particles/inner_ring"
                                              : "/particles/housing";
}

// --- rolling elements ------------------------------------------------------------------

output::XdmfPart point_part(output::H5File& file, const std::string& group, std::size_t particles,
                            std::optional<double> radius, bool static_geometry) {
  std::vector<std::int64_t> index(particles);
  for (std::size_t i = 0; i < particles; ++i) index[i] = std::int64_t(i);
  file.write_dataset(group + "/vertex_index", std::span<const std::int64_t>(index), {particles});
  if (radius) {
    file.write_dataset(group + "/radius", std::vector<double>(particles, *radius), {particles});
    set_unit(file, group + "/radius", "m");
  }
  output::XdmfPart part;
  part.name = group.substr(std::string("/particles/").size());
  part.particles = particles;
  part.position_dataset = group + (static_geometry ? "/position" : "/position/value");
  part.static_geometry = static_geometry;
  part.radius_dataset = group + "/radius";
  part.vertex_dataset = group + "/vertex_index";
  return part;
}

RollingElementsChannel::RollingElementsChannel(Recorder& recorder,
                                               const mechanics::BearingGeometry& geometry)
    : position_(
          recorder.frame_series("/particles/balls/position", {std::size_t(geometry.balls), 2})),
      angle_(recorder.frame_series("/particles/balls/angle", {std::size_t(geometry.balls)})),
      spin_(recorder.frame_series("/particles/balls/spin", {std::size_t(geometry.balls)})),
      cage_angle_(recorder.frame_series("/particles/cage/angle", {std::size_t(geometry.balls)})),
      cage_position_(
          recorder.frame_series("/particles/cage/position", {std::size_t(geometry.balls), 2})),
      cage_speed_(recorder.frame_series("/observables/cage_speed", {})),
      pitch_radius_(geometry.pitch_radius()),
      xy_(2 * std::size_t(geometry.balls)) {
  output::H5File& file = recorder.file();
  const auto Z = std::size_t(geometry.balls);
  set_unit(file, "/particles/balls/position", "m");
  set_unit(file, "/particles/balls/angle", "rad");
  set_unit(file, "/particles/balls/spin", "rad s-1");
  set_unit(file, "/particles/cage/angle", "rad");
  set_unit(file, "/particles/cage/position", "m");
  file.set_attribute("/particles/cage/position", "meaning",
                     "the cage elements' centres on the pitch circle (from angle) [m]");
  set_unit(file, "/observables/cage_speed", "rad s-1");
  write_h5md_box(file, "/particles/balls");
  write_h5md_box(file, "/particles/cage");
  output::XdmfPart balls = point_part(file, "/particles/balls", Z, geometry.ball_radius);
  balls.fields = {{"angle", "/particles/balls/angle/value"},
                  {"spin", "/particles/balls/spin/value"}};
  recorder.add_xdmf_part(std::move(balls));
  output::XdmfPart cage = point_part(file, "/particles/cage", Z, geometry.cage_radius);
  cage.fields = {{"angle", "/particles/cage/angle/value"}};
  recorder.add_xdmf_part(std::move(cage));
}

void RollingElementsChannel::append(long long step, double t, mechanics::BearingModel& model) {
  for (int b = 0; b < model.balls(); ++b) {
    xy_[2 * b] = model.ball_x()[b];
    xy_[2 * b + 1] = model.ball_y()[b];
  }
  position_.append(step, t, xy_.data());
  angle_.append(step, t, model.ball_angle().data());
  spin_.append(step, t, model.ball_spin().data());
  const auto cage = model.cage_angle();
  cage_angle_.append(step, t, cage.data());
  for (std::size_t c = 0; c < cage.size(); ++c) {
    xy_[2 * c] = pitch_radius_ * std::cos(cage[c]);
    xy_[2 * c + 1] = pitch_radius_ * std::sin(cage[c]);
  }
  cage_position_.append(step, t, xy_.data());
  const double w = model.mean_cage_speed();
  cage_speed_.append(step, t, &w);
}

BallLoadChannel::BallLoadChannel(Recorder& recorder, int balls)
    : psi_(recorder.frame_series("/observables/ball_psi", {std::size_t(balls)})),
      outer_(recorder.frame_series("/observables/ball_load", {std::size_t(balls)})),
      inner_(recorder.frame_series("/observables/ball_load_inner", {std::size_t(balls)})) {
  recorder.file().set_attribute("/observables/ball_load", "meaning",
                                "radial load Q of each ball from the outer race [N]");
  set_unit(recorder.file(), "/observables/ball_psi", "rad");
  set_unit(recorder.file(), "/observables/ball_load", "N");
  set_unit(recorder.file(), "/observables/ball_load_inner", "N");
}

void BallLoadChannel::append(long long step, double t, mechanics::BearingModel& model) {
  const auto& loads = model.ball_loads();
  psi_.append(step, t, loads.psi.data());
  outer_.append(step, t, loads.outer_Q.data());
  inner_.append(step, t, loads.inner_Q.data());
}

ShaftChannel::ShaftChannel(Recorder& recorder, const mechanics::BearingGeometry& geometry)
    : shaft_(recorder.frame_series("/observables/shaft", {6})),
      energy_(recorder.frame_series("/observables/energy", {2})),
      position_(recorder.frame_series("/particles/shaft/position", {1, 2})),
      angle_(recorder.frame_series("/particles/shaft/angle", {1})) {
  output::H5File& file = recorder.file();
  file.set_attribute("/observables/shaft", "columns",
                     "x [m], y [m], angle [rad], speed [rad/s], friction torque [N m], "
                     "deflection along the load [m]");
  file.set_attribute("/observables/energy", "columns", "kinetic [J], elastic [J]");
  set_column_units(file, "/observables/shaft", {"m", "m", "rad", "rad s-1", "N m", "m"});
  set_unit(file, "/observables/energy", "J");
  // The shaft as one particle of the bore's radius (for ParaView's glyphs).
  set_unit(file, "/particles/shaft/position", "m");
  set_unit(file, "/particles/shaft/angle", "rad");
  write_h5md_box(file, "/particles/shaft");
  output::XdmfPart shaft = point_part(file, "/particles/shaft", 1,
                                      geometry.inner_race_radius - geometry.inner_ring_thickness);
  shaft.fields = {{"angle", "/particles/shaft/angle/value"}};
  recorder.add_xdmf_part(std::move(shaft));
}

void ShaftChannel::append(long long step, double t, mechanics::BearingModel& model) {
  const double shaft[6] = {model.shaft_x(),
                           model.shaft_y(),
                           model.shaft_angle(),
                           model.shaft_speed(),
                           model.shaft_friction_torque(),
                           model.shaft_deflection()};
  shaft_.append(step, t, shaft);
  position_.append(step, t, shaft);
  angle_.append(step, t, shaft + 2);
  const auto e = model.energy();
  const double energies[2] = {e.kinetic, e.potential};
  energy_.append(step, t, energies);
}

MicroContactChannel::MicroContactChannel(Recorder& recorder)
    : table_(recorder.file().create_frame_table("/observables/micro_contacts",
                                                {{"ball", DType::int64},
                                                 {"race", DType::int64},
                                                 {"particle", DType::int64},
                                                 {"normal_force", DType::float64},
                                                 {"x", DType::float64},
                                                 {"y", DType::float64},
                                                 {"position", DType::float64, {2}}})) {
  recorder.file().set_attribute("/observables/micro_contacts", "race", "0 = outer, 1 = inner");
  set_unit(recorder.file(), "/observables/micro_contacts/normal_force", "N");
  set_unit(recorder.file(), "/observables/micro_contacts/x", "m");
  set_unit(recorder.file(), "/observables/micro_contacts/y", "m");
  // (x, y) again as one (rows, 2) dataset: ParaView's Xdmf3 readers draw points only from
  // XY geometry, not from separate X and Y items (docs/output.md, "ParaView").
  set_unit(recorder.file(), "/observables/micro_contacts/position", "m");
  frame_rows_ = std::make_shared<std::vector<std::array<std::size_t, 2>>>();
  output::XdmfPart part;
  part.name = "micro_contacts";
  part.frame_rows = frame_rows_;
  part.position_dataset = "/observables/micro_contacts/position";
  part.vertex_dataset = "/observables/micro_contacts/vertex_index";
  part.fields = {{"normal_force", "/observables/micro_contacts/normal_force"}};
  recorder.add_xdmf_part(std::move(part));
}

void MicroContactChannel::append(long long step, double t, mechanics::BearingModel& model) {
  for (const auto& c : model.micro_contacts()) {
    table_.column(0).append(std::int64_t(c.ball));
    table_.column(1).append(std::int64_t(c.race));
    table_.column(2).append(std::int64_t(c.particle));
    table_.column(3).append(c.normal_force);
    table_.column(4).append(c.x);
    table_.column(5).append(c.y);
    const double xy[2] = {c.x, c.y};
    table_.column(6).append(std::span<const double>(xy, 2));
  }
  const std::size_t count = model.micro_contacts().size();
  frame_rows_->push_back({rows_, count});
  rows_ += count;
  table_.end_frame(step, t);
}

// --- moving particles -------------------------------------------------------------------

RigidInnerRingChannel::RigidInnerRingChannel(Recorder& recorder,
                                             const mechanics::BearingModel& model)
    : position_(recorder.file().create_time_series(
          "/particles/inner_ring/current_position",
          {model.ring_packing(mechanics::inner_race).size(), 2}, DType::float64, {1, 0})) {
  const std::string group = "/particles/inner_ring";
  const std::size_t n = model.ring_packing(mechanics::inner_race).size();
  set_unit(recorder.file(), group + "/current_position", "m");
  recorder.file().set_attribute(group + "/current_position", "meaning",
                                "world positions: shaft position + R(shaft angle)·position [m]");
  output::XdmfPart xdmf = point_part(recorder.file(), group, n, std::nullopt);
  xdmf.position_dataset = group + "/current_position/value";
  recorder.add_xdmf_part(std::move(xdmf));
  xy_.resize(2 * n);
}

void RigidInnerRingChannel::append(long long step, double t, mechanics::BearingModel& model) {
  const mechanics::Packing& ring = model.ring_packing(mechanics::inner_race);
  const double c = std::cos(model.shaft_angle()), s = std::sin(model.shaft_angle());
  const double x0 = model.shaft_x(), y0 = model.shaft_y();
  for (std::size_t i = 0; i < ring.size(); ++i) {
    xy_[2 * i] = x0 + c * ring.x[i] - s * ring.y[i];
    xy_[2 * i + 1] = y0 + s * ring.x[i] + c * ring.y[i];
  }
  position_.append(step, t, xy_);
}

PartFieldsChannel::PartFieldsChannel(Recorder& recorder, mechanics::BearingModel& model, int part)
    : part_(part) {
  const mechanics::ParticleFields& fields = *model.particle_fields();
  const std::size_t n = fields.part_size(part);
  const std::string group = part_group(part);
  output::H5File& file = recorder.file();
  const output::SeriesOptions one_frame{1, 0};
  position_ =
      file.create_time_series(group + "/current_position", {n, 2}, DType::float64, one_frame);
  displacement_ =
      file.create_time_series(group + "/displacement", {n, 2}, DType::float64, one_frame);
  file.set_attribute(group + "/displacement", "meaning",
                     part == mechanics::part_inner_ring
                         ? "from the as-built place, in the shaft's frame (elastic) [m]"
                         : "from the as-built place, world frame [m]");
  set_unit(file, group + "/current_position", "m");
  set_unit(file, group + "/displacement", "m");
  // Its radius dataset is the packing's (write_particles).
  output::XdmfPart xdmf = point_part(file, group, n, std::nullopt);
  xdmf.position_dataset = group + "/current_position/value";
  xdmf.fields = {{"displacement_x", group + "/displacement/value", 2, 0},
                 {"displacement_y", group + "/displacement/value", 2, 1}};
  if (fields.has_stress()) {
    stress_ = file.create_time_series(group + "/stress", {n, 3}, DType::float64, one_frame);
    von_mises_ = file.create_time_series(group + "/von_mises", {n}, DType::float64, one_frame);
    file.set_attribute(group + "/stress", "columns", "xx, yy, xy [Pa] (Love-Weber)");
    file.set_attribute(group + "/von_mises", "meaning", "plane-stress von Mises [Pa]");
    set_unit(file, group + "/stress", "Pa");
    set_unit(file, group + "/von_mises", "Pa");
    xdmf.fields.push_back({"von_mises", group + "/von_mises/value", 1, 0});
    xdmf.fields.push_back({"stress_xx", group + "/stress/value", 3, 0});
    xdmf.fields.push_back({"stress_yy", group + "/stress/value", 3, 1});
    xdmf.fields.push_back({"stress_xy", group + "/stress/value", 3, 2});
  }
  recorder.add_xdmf_part(std::move(xdmf));
}

void PartFieldsChannel::append(long long step, double t, mechanics::BearingModel& model) {
  mechanics::ParticleFields& fields = *model.particle_fields();
  fields.part_positions(part_, xy_);
  position_->append(step, t, xy_.data());
  fields.part_displacements(part_, xy_);
  displacement_->append(step, t, xy_.data());
  if (stress_) {
    fields.part_stress(part_, stress_values_, von_mises_values_);
    stress_->append(step, t, stress_values_.data());
    von_mises_->append(step, t, von_mises_values_.data());
  }
}

// --- electrical samples -----------------------------------------------------------------

ResistanceChannel::ResistanceChannel(Recorder& recorder, const RunPlan& plan, int balls)
    : resistance_(recorder.sample_series("/observables/resistance", {})),
      ball_resistance_(
          recorder.sample_series("/observables/ball_resistance", {std::size_t(balls)})),
      conducting_(recorder.sample_series("/observables/conducting_balls", {})),
      open_(recorder.sample_series("/observables/open_circuit", {}, DType::int64)) {
  output::H5File& file = recorder.file();
  set_unit(file, "/observables/resistance", "Ohm");
  set_unit(file, "/observables/ball_resistance", "Ohm");
  file.set_attribute("/observables/open_circuit", "meaning",
                     "1 = no conducting path between the rings at this sample (resistance inf), "
                     "0 = closed");
  file.set_attribute("/observables/resistance", "meaning",
                     "resistance between the inner and the outer ring [ohm]; inf = open "
                     "(flagged in /observables/open_circuit)");
  file.set_attribute("/observables/resistance", "sample_rate_hz", plan.electrical.sample_rate);
  file.set_attribute("/observables/resistance", "model", plan.electrical.model);
  file.set_attribute("/observables/resistance", "backend", plan.electrical.backend);
}

void ResistanceChannel::append(long long step, double t, const coupling::ElectricalSample& s) {
  resistance_.append(step, t, &s.resistance);
  ball_resistance_.append(step, t, s.ball_resistance.data());
  const double conducting = s.conducting_balls;
  conducting_.append(step, t, &conducting);
  const std::int64_t open = std::isfinite(s.resistance) ? 0 : 1;
  open_.append(step, t, &open);
}

FilmChannel::FilmChannel(Recorder& recorder, const RunPlan& plan, int balls)
    : impedance_(recorder.sample_series("/observables/impedance", {2})),
      capacitance_(recorder.sample_series("/observables/capacitance", {})),
      lambda_(recorder.sample_series("/observables/lambda", {std::size_t(balls), 2})),
      regime_(
          recorder.sample_series("/observables/regime", {std::size_t(balls), 2}, DType::int64)) {
  output::H5File& file = recorder.file();
  file.set_attribute("/observables/resistance", "meaning",
                     "DC resistance between the rings (capacitors open: in full film the "
                     "oil's) [ohm]; inf = open (flagged in /observables/open_circuit)");
  file.set_attribute("/observables/impedance", "columns", "|Z| [ohm], phase [deg]");
  set_column_units(file, "/observables/impedance", {"Ohm", "deg"});
  set_unit(file, "/observables/capacitance", "F");
  file.set_attribute("/observables/impedance", "frequency_hz",
                     plan.electrical.lubrication.measurement_frequency);
  file.set_attribute("/observables/capacitance", "meaning",
                     "Im(1/Z)/omega at the measurement frequency [F]");
  file.set_attribute("/observables/lambda", "meaning",
                     "film parameter of each ball's contact, columns race 0 = outer, 1 = "
                     "inner; nan = unloaded");
  file.set_attribute("/observables/regime", "meaning",
                     "0 = boundary, 1 = mixed, 2 = full film, -1 = unloaded; columns race 0 = "
                     "outer, 1 = inner");
  file.set_attribute("/observables/impedance", "lubricant",
                     plan.electrical.lubrication.lubricant.name);
}

void FilmChannel::append(long long step, double t, const coupling::ElectricalSample& s) {
  if (!s.lubricated) return;
  const double zp[2] = {std::abs(s.impedance), std::arg(s.impedance) * 180.0 / std::numbers::pi};
  impedance_.append(step, t, zp);
  capacitance_.append(step, t, &s.capacitance);
  lambda_.append(step, t, s.lambda.data());
  const std::vector<std::int64_t> regime(s.regime.begin(), s.regime.end());
  regime_.append(step, t, regime.data());
}

}  // namespace bearingsim::app
