#include "mixlab/dem/output.h"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <system_error>

#include "mixlab/dem/atomic_file.h"
#include "mixlab/dem/errors.h"

namespace mixlab::dem {
namespace {

std::ostringstream stream17() {
  std::ostringstream os;
  os.precision(17);
  return os;
}

}  // namespace

std::string vtp_text(const Snapshot& s) {
  auto os = stream17();
  const std::size_t nd = s.disks.size(), nc = s.contacts.size();
  os << "<?xml version=\"1.0\"?>\n"
     << "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
     << "<!-- mixlab DEM snapshot: step " << s.step << ", time " << s.time
     << " s, max_force = " << to_string(s.max_force_definition) << " -->\n"
     << "<PolyData>\n"
     << "<Piece NumberOfPoints=\"" << nd + nc << "\" NumberOfVerts=\"" << nd
     << "\" NumberOfLines=\"" << nc << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  os << "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const DiskSnapshot& d : s.disks) os << d.position.x << ' ' << d.position.y << " 0\n";
  for (const ContactSnapshot& c : s.contacts) os << c.point.x << ' ' << c.point.y << " 0\n";
  os << "</DataArray></Points>\n";
  auto point_scalar = [&](const char* name, const char* type, auto get) {
    os << "<DataArray type=\"" << type << "\" Name=\"" << name << "\" format=\"ascii\">\n";
    for (const DiskSnapshot& d : s.disks) os << get(d) << '\n';
    for (std::size_t c = 0; c < nc; ++c) os << "0\n";
    os << "</DataArray>\n";
  };
  auto point_vector = [&](const char* name, auto get) {
    os << "<DataArray type=\"Float64\" Name=\"" << name
       << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const DiskSnapshot& d : s.disks) {
      const Vec2 v = get(d);
      os << v.x << ' ' << v.y << " 0\n";
    }
    for (std::size_t c = 0; c < nc; ++c) os << "0 0 0\n";
    os << "</DataArray>\n";
  };
  os << "<PointData Scalars=\"radius\">\n";
  point_scalar("radius", "Float64", [](const DiskSnapshot& d) { return d.radius; });
  point_vector("velocity", [](const DiskSnapshot& d) { return d.velocity; });
  point_vector("force", [](const DiskSnapshot& d) { return d.force; });
  point_scalar("spin", "Float64", [](const DiskSnapshot& d) { return d.spin; });
  point_scalar("phase", "Int32", [](const DiskSnapshot& d) { return static_cast<int>(d.phase); });
  point_scalar("grain", "Int32", [](const DiskSnapshot& d) { return d.grain; });
  os << "</PointData>\n";
  os << "<Verts><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < nd; ++k) os << k << '\n';
  os << "</DataArray><DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < nd; ++k) os << k + 1 << '\n';
  os << "</DataArray></Verts>\n";
  os << "<Lines><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < nc; ++c) {
    const ContactSnapshot& ct = s.contacts[c];
    os << ct.i << ' ' << (ct.wall ? nd + c : ct.j) << '\n';
  }
  os << "</DataArray><DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < nc; ++c) os << 2 * (c + 1) << '\n';
  os << "</DataArray></Lines>\n";
  // Cell data: vertices first (zeros), then lines.
  auto cell_array = [&](const char* name, const char* type, auto get) {
    os << "<DataArray type=\"" << type << "\" Name=\"" << name << "\" format=\"ascii\">\n";
    for (std::size_t k = 0; k < nd; ++k) os << "0\n";
    for (const ContactSnapshot& c : s.contacts) os << get(c) << '\n';
    os << "</DataArray>\n";
  };
  os << "<CellData Scalars=\"fn\">\n";
  cell_array("fn", "Float64", [](const ContactSnapshot& c) { return c.fn; });
  cell_array("fs", "Float64", [](const ContactSnapshot& c) { return c.fs; });
  cell_array("max_force", "Float64", [](const ContactSnapshot& c) { return c.max_force; });
  cell_array("type", "Int32", [](const ContactSnapshot& c) { return static_cast<int>(c.type); });
  cell_array("bonded", "Int32", [](const ContactSnapshot& c) { return c.bonded ? 1 : 0; });
  cell_array("broke", "Int32", [](const ContactSnapshot& c) { return static_cast<int>(c.broke); });
  os << "</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return os.str();
}

std::string time_series_csv(const TimeSeries& ts) {
  auto os = stream17();
  os << "step,time_s";
  auto load_header = [&](const std::string& name) {
    os << ',' << name << "_fx_N," << name << "_fy_N," << name << "_ux_m," << name << "_uy_m";
  };
  for (const auto& n : ts.wall_names) load_header(n);
  for (const auto& n : ts.group_names) load_header(n);
  os << ",intact_AA,intact_MM,intact_AM,energies_step,kinetic_J,elastic_J,boundary_work_J,"
        "damping_J,friction_J,breakage_J,imbalance_J\n";
  for (const TimeSeriesRow& row : ts.rows) {
    os << row.step << ',' << row.time;
    auto load = [&](const LoadReading& r) {
      os << ',' << r.force.x << ',' << r.force.y << ',' << r.displacement.x << ','
         << r.displacement.y;
    };
    for (const auto& r : row.walls) load(r);
    for (const auto& r : row.groups) load(r);
    const Energies& e = row.energies;
    os << ',' << row.intact_bonds[0] << ',' << row.intact_bonds[1] << ',' << row.intact_bonds[2]
       << ',' << row.energies_step << ',' << e.kinetic << ',' << e.elastic << ',' << e.boundary_work
       << ',' << e.damping << ',' << e.friction << ',' << e.breakage << ',' << e.imbalance()
       << '\n';
  }
  return os.str();
}

void write_vtp(const Snapshot& snapshot, const std::filesystem::path& path) {
  write_file_atomic(path, vtp_text(snapshot));
}

void write_time_series_csv(const TimeSeries& series, const std::filesystem::path& path) {
  write_file_atomic(path, time_series_csv(series));
}

}  // namespace mixlab::dem
