#include "output/xdmf.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace bearingsim::output {
namespace {

// A hyperslab of frame k of a (frames, N[, C]) dataset: the result is N values.
void slab(std::ostream& os, const std::string& h5, const std::string& dataset, std::size_t frames,
          std::size_t k, std::size_t n, int components, int component, int width,
          const std::string& indent) {
  os << indent << "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" << n;
  if (width > 1) os << " " << width;
  os << "\" Type=\"HyperSlab\">\n";
  if (components > 1) {
    os << indent << "  <DataItem Dimensions=\"3 3\" Format=\"XML\">" << k << " 0 " << component
       << " 1 1 1 1 " << n << " " << width << "</DataItem>\n";
    os << indent << "  <DataItem Dimensions=\"" << frames << " " << n << " " << components
       << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5 << ":" << dataset
       << "</DataItem>\n";
  } else {
    os << indent << "  <DataItem Dimensions=\"3 2\" Format=\"XML\">" << k << " 0 1 1 1 " << n
       << "</DataItem>\n";
    os << indent << "  <DataItem Dimensions=\"" << frames << " " << n
       << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5 << ":" << dataset
       << "</DataItem>\n";
  }
  os << indent << "</DataItem>\n";
}

// Rows [offset, offset + count) of a 1-D dataset of `rows` values.
void row_slab(std::ostream& os, const std::string& h5, const std::string& dataset, std::size_t rows,
              std::size_t offset, std::size_t count, const std::string& indent) {
  os << indent << "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" << count
     << "\" Type=\"HyperSlab\">\n"
     << indent << "  <DataItem Dimensions=\"3 1\" Format=\"XML\">" << offset << " 1 " << count
     << "</DataItem>\n"
     << indent << "  <DataItem Dimensions=\"" << rows
     << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5 << ":" << dataset
     << "</DataItem>\n"
     << indent << "</DataItem>\n";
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
     << "\" NodesPerElement=\"1\">\n"
     << in << "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" << count
     << "\" Type=\"HyperSlab\">\n"
     << in << "  <DataItem Dimensions=\"3 1\" Format=\"XML\">0 1 " << count << "</DataItem>\n"
     << in << "  <DataItem Dimensions=\"" << p.particles
     << "\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">" << h5 << ":" << p.vertex_dataset
     << "</DataItem>\n"
     << in << "</DataItem>\n"
     << "          </Topology>\n"
     << "          <Geometry GeometryType=\"X_Y\">\n";
  row_slab(os, h5, p.x_dataset, total, offset, count, in);
  row_slab(os, h5, p.y_dataset, total, offset, count, in);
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
