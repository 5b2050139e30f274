#include "output/xdmf.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace bearingsim::output {
namespace {

// An HDF DataItem that reads a hyperslab of `dataset`, in libXdmf3's own form
// `file:/dataset|start:stride:count:dataspace` (each a list over the dataset's axes).
// ParaView's Xdmf3 readers (its default for .xdmf) read only this form: they take an
// ItemType="HyperSlab" item's type before reading it, find none and crash (docs/output.md,
// "ParaView").
void hdf_slab(std::ostream& os, const std::string& h5, const std::string& dataset,
              const std::string& dimensions, const std::vector<std::size_t>& start,
              const std::vector<std::size_t>& count, const std::vector<std::size_t>& dataspace,
              const char* number_type, const std::string& indent) {
  const auto list = [&os](const std::vector<std::size_t>& values) {
    for (std::size_t i = 0; i < values.size(); ++i) os << (i ? " " : "") << values[i];
  };
  os << indent << "<DataItem Dimensions=\"" << dimensions << "\" NumberType=\"" << number_type
     << "\" Precision=\"8\" Format=\"HDF\">" << h5 << ":" << dataset << "|";
  list(start);
  os << ":";
  list(std::vector<std::size_t>(start.size(), 1));
  os << ":";
  list(count);
  os << ":";
  list(dataspace);
  os << "</DataItem>\n";
}

// Frame k of a (frames, N[, C]) dataset: N values (width 1: component `component` of C) or
// N×width values (the positions, width = C = 2).
void slab(std::ostream& os, const std::string& h5, const std::string& dataset, std::size_t frames,
          std::size_t k, std::size_t n, int components, int component, int width,
          const std::string& indent) {
  const std::string dimensions = std::to_string(n) + (width > 1 ? " " + std::to_string(width) : "");
  const auto c = static_cast<std::size_t>(components);
  if (components > 1)
    hdf_slab(os, h5, dataset, dimensions, {k, 0, static_cast<std::size_t>(component)},
             {1, n, static_cast<std::size_t>(width)}, {frames, n, c}, "Float", indent);
  else
    hdf_slab(os, h5, dataset, dimensions, {k, 0}, {1, n}, {frames, n}, "Float", indent);
}

// Rows [offset, offset + count) of a 1-D dataset of `rows` values.
void row_slab(std::ostream& os, const std::string& h5, const std::string& dataset, std::size_t rows,
              std::size_t offset, std::size_t count, const std::string& indent,
              const char* number_type = "Float") {
  hdf_slab(os, h5, dataset, std::to_string(count), {offset}, {count}, {rows}, number_type, indent);
}

// Frame k of a ragged part (XdmfPart::frame_rows): nothing when the frame has no rows.
void write_ragged_part(std::ostream& os, const std::string& h5, const XdmfPart& p, std::size_t k) {
  const auto& rows = *p.frame_rows;
  if (k >= rows.size() || rows[k][1] == 0) return;
  const std::size_t total = rows.back()[0] + rows.back()[1];
  const std::size_t offset = rows[k][0], count = rows[k][1];
  const std::string in = "            ";
  os << "        <Grid Name=\"" << p.name << "\" GridType=\"Uniform\">\n"
     << "          <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << count
     << "\" NodesPerElement=\"1\">\n";
  row_slab(os, h5, p.vertex_dataset, p.particles, 0, count, in, "Int");
  os << "          </Topology>\n"
     << "          <Geometry GeometryType=\"XY\">\n";
  hdf_slab(os, h5, p.position_dataset, std::to_string(count) + " 2", {offset, 0}, {count, 2},
           {total, 2}, "Float", in);
  os << "          </Geometry>\n";
  for (const XdmfScalar& f : p.fields) {
    os << "          <Attribute Name=\"" << f.name
       << "\" AttributeType=\"Scalar\" Center=\"Node\">\n";
    row_slab(os, h5, f.dataset, total, offset, count, in);
    os << "          </Attribute>\n";
  }
  os << "        </Grid>\n";
}

}  // namespace

void write_particles_xdmf(const std::filesystem::path& path, const std::string& h5_name,
                          const std::vector<XdmfPart>& parts, const std::vector<double>& times) {
  std::ostringstream os;
  os.precision(17);
  const std::size_t frames = times.size();
  os << "<?xml version=\"1.0\" ?>\n"
     << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
     << "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
     << "  <Domain>\n"
     << "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < frames; ++k) {
    os << "      <Grid Name=\"frame " << k << "\" GridType=\"Collection\" "
       << "CollectionType=\"Spatial\">\n"
       << "        <Time Value=\"" << times[k] << "\" />\n";
    for (const XdmfPart& p : parts) {
      if (p.frame_rows) {
        write_ragged_part(os, h5_name, p, k);
        continue;
      }
      const std::string in = "            ";
      os << "        <Grid Name=\"" << p.name << "\" GridType=\"Uniform\">\n"
         << "          <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << p.particles
         << "\" NodesPerElement=\"1\">\n"
         << in << "<DataItem Dimensions=\"" << p.particles
         << "\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">" << h5_name << ":"
         << p.vertex_dataset << "</DataItem>\n"
         << "          </Topology>\n"
         << "          <Geometry GeometryType=\"XY\">\n";
      if (p.static_geometry)
        os << in << "<DataItem Dimensions=\"" << p.particles
           << " 2\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5_name << ":"
           << p.position_dataset << "</DataItem>\n";
      else
        slab(os, h5_name, p.position_dataset, frames, k, p.particles, 2, 0, 2, in);
      os << "          </Geometry>\n"
         << "          <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n"
         << in << "<DataItem Dimensions=\"" << p.particles
         << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5_name << ":"
         << p.radius_dataset << "</DataItem>\n"
         << "          </Attribute>\n";
      for (const XdmfScalar& f : p.fields) {
        os << "          <Attribute Name=\"" << f.name
           << "\" AttributeType=\"Scalar\" Center=\"Node\">\n";
        if (f.static_data)
          os << in << "<DataItem Dimensions=\"" << p.particles << "\" NumberType=\""
             << (f.integer ? "Int" : "Float") << "\" Precision=\"8\" Format=\"HDF\">" << h5_name
             << ":" << f.dataset << "</DataItem>\n";
        else
          slab(os, h5_name, f.dataset, frames, k, p.particles, f.components, f.component, 1, in);
        os << "          </Attribute>\n";
      }
      os << "        </Grid>\n";
    }
    os << "      </Grid>\n";
  }
  os << "    </Grid>\n  </Domain>\n</Xdmf>\n";
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << os.str();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace bearingsim::output
