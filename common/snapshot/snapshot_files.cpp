#include "snapshot/snapshot_files.hpp"

#include <charconv>
#include <iomanip>
#include <istream>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace granlab::snapshot {

namespace {

std::string exact(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back
  return std::string(buf, r.ptr);
}

template <class F>
void data_array(std::ostream& out, const char* type, const char* name, int components,
                std::size_t n, F value) {
  out << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\" NumberOfComponents=\""
      << components << "\" format=\"ascii\">\n          ";
  for (std::size_t i = 0; i < n; ++i) out << value(i) << (i + 1 < n ? " " : "");
  out << "\n        </DataArray>\n";
}

void poly_data(std::ostream& out, std::size_t n, const std::vector<double>& x,
               const std::vector<double>& y, const SnapshotFrame* grains, double bottom_radius) {
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <PolyData>\n"
      << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n
      << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
         "      <PointData Scalars=\"Radius\" Vectors=\"Velocity\">\n";
  if (grains) {
    const SnapshotFrame& f = *grains;
    data_array(out, "Float64", "Radius", 1, n, [&](std::size_t i) { return exact(f.radius[i]); });
    data_array(out, "Float64", "Velocity", 3, n,
               [&](std::size_t i) { return exact(f.vx[i]) + " " + exact(f.vy[i]) + " 0"; });
    data_array(out, "Float64", "AngularVelocity", 3, n,
               [&](std::size_t i) { return "0 0 " + exact(f.w[i]); });
    data_array(out, "Float64", "Mass", 1, n, [&](std::size_t i) { return exact(f.mass[i]); });
    data_array(out, "Int32", "Contacts", 1, n, [&](std::size_t i) { return f.contacts[i]; });
    data_array(out, "Int32", "Id", 1, n, [&](std::size_t i) { return i + 1; });
  } else {
    data_array(out, "Float64", "Radius", 1, n, [&](std::size_t) { return exact(bottom_radius); });
  }
  out << "      </PointData>\n      <Points>\n";
  data_array(out, "Float64", "Points", 3, n,
             [&](std::size_t i) { return exact(x[i]) + " " + exact(y[i]) + " 0"; });
  out << "      </Points>\n      <Verts>\n";
  data_array(out, "Int64", "connectivity", 1, n, [](std::size_t i) { return i; });
  data_array(out, "Int64", "offsets", 1, n, [](std::size_t i) { return i + 1; });
  out << "      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
}

double to_double(const std::string& s, int line) {
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc{} || r.ptr != s.data() + s.size())
    throw std::runtime_error("dump line " + std::to_string(line) + ": '" + s + "' is not a number");
  return v;
}

}  // namespace

void write_vtp(std::ostream& out, const SnapshotFrame& f) {
  poly_data(out, f.x.size(), f.x, f.y, &f, 0);
}

void write_bottom_vtp(std::ostream& out, const SnapshotFrame& f) {
  const std::vector<double> y(f.bottom_x.size(), 0.0);
  std::vector<double> x = f.bottom_x;
  if (f.lab_frame)
    for (double& v : x) v += f.container_x;
  poly_data(out, x.size(), x, y, nullptr, f.bottom_radius);
}

void write_pvd(std::ostream& out, const std::vector<PvdEntry>& entries) {
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <Collection>\n";
  for (const PvdEntry& e : entries)
    out << "    <DataSet timestep=\"" << exact(e.time) << "\" part=\"" << e.part << "\" file=\""
        << e.file << "\"/>\n";
  out << "  </Collection>\n</VTKFile>\n";
}

void write_dump(std::ostream& out, const SnapshotFrame& f, double length, double height) {
  const double x0 = f.lab_frame ? f.container_x : 0.0;
  out << "ITEM: TIMESTEP\n"
      << f.step << "\nITEM: NUMBER OF ATOMS\n"
      << f.x.size() << "\nITEM: BOX BOUNDS pp ff pp\n"
      << exact(x0) << " " << exact(x0 + length) << "\n0 " << exact(height) << "\n"
      << "-0.5 0.5\nITEM: ATOMS id type x y z vx vy vz omegaz radius mass contacts\n";
  for (std::size_t i = 0; i < f.x.size(); ++i)
    out << i + 1 << " 1 " << exact(f.x[i]) << " " << exact(f.y[i]) << " 0 " << exact(f.vx[i]) << " "
        << exact(f.vy[i]) << " 0 " << exact(f.w[i]) << " " << exact(f.radius[i]) << " "
        << exact(f.mass[i]) << " " << f.contacts[i] << "\n";
}

std::vector<SnapshotFrame> read_dump(std::istream& in) {
  std::vector<SnapshotFrame> frames;
  std::string text;
  int line = 0;
  auto next = [&](const char* what) {
    if (!std::getline(in, text))
      throw std::runtime_error("dump ends at line " + std::to_string(line) + ", " + what +
                               " expected");
    ++line;
    return text;
  };
  while (std::getline(in, text)) {
    ++line;
    if (text.empty()) continue;
    if (text != "ITEM: TIMESTEP")
      throw std::runtime_error("dump line " + std::to_string(line) + ": 'ITEM: TIMESTEP' expected");
    SnapshotFrame f;
    f.step = std::int64_t(to_double(next("a timestep"), line));
    next("ITEM: NUMBER OF ATOMS");
    const auto n = std::size_t(to_double(next("an atom count"), line));
    next("ITEM: BOX BOUNDS");
    for (int k = 0; k < 3; ++k) next("box bounds");
    if (next("ITEM: ATOMS").rfind("ITEM: ATOMS id type x y z vx vy vz omegaz radius", 0) != 0)
      throw std::runtime_error("dump line " + std::to_string(line) + ": not our ATOMS columns");
    for (std::size_t i = 0; i < n; ++i) {
      std::istringstream row(next("an atom"));
      std::vector<std::string> c;
      for (std::string w; row >> w;) c.push_back(w);
      if (c.size() < 12)
        throw std::runtime_error("dump line " + std::to_string(line) + ": 12 columns expected");
      f.x.push_back(to_double(c[2], line));
      f.y.push_back(to_double(c[3], line));
      f.vx.push_back(to_double(c[5], line));
      f.vy.push_back(to_double(c[6], line));
      f.w.push_back(to_double(c[8], line));
      f.radius.push_back(to_double(c[9], line));
      f.mass.push_back(to_double(c[10], line));
      f.contacts.push_back(int(to_double(c[11], line)));
    }
    frames.push_back(std::move(f));
  }
  return frames;
}

}  // namespace granlab::snapshot
