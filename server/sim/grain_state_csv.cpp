#include "sim/grain_state_csv.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <fstream>
#include <map>
#include <sstream>

#include "scene/field_error.hpp"

namespace granlab {

std::vector<GrainInit> read_grain_state_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidInput({{"--initial-state", path, "a readable CSV file"}});
  std::string line;
  if (!std::getline(in, line))
    throw InvalidInput({{"--initial-state", path, "a header line x,y,radius[,vx,vy,w]"}});
  std::map<std::string, int> column;
  {
    std::stringstream h(line);
    std::string name;
    for (int c = 0; std::getline(h, name, ','); ++c) column[name] = c;
  }
  for (const char* needed : {"x", "y", "radius"})
    if (!column.count(needed))
      throw InvalidInput({{"--initial-state", path + " header \"" + line + "\"",
                           std::string("columns x, y, radius (and optionally vx, vy, w); no ") +
                               needed}});
  std::vector<GrainInit> grains;
  for (int row = 2; std::getline(in, line); ++row) {
    if (line.empty()) continue;
    std::vector<double> v;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) {
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str() || !std::isfinite(x))
        throw InvalidInput({{"--initial-state", path + " line " + std::to_string(row) + ": \"" +
                                                    cell + "\"",
                             "finite numbers"}});
      v.push_back(x);
    }
    auto get = [&](const char* name) {
      auto it = column.find(name);
      return it == column.end() || it->second >= int(v.size()) ? 0.0 : v[it->second];
    };
    GrainInit g;
    g.x = get("x");
    g.y = get("y");
    g.radius = get("radius");
    g.vx = get("vx");
    g.vy = get("vy");
    g.w = get("w");
    if (!(g.radius > 0))
      throw InvalidInput({{"--initial-state", path + " line " + std::to_string(row) + " radius",
                           "a radius > 0"}});
    grains.push_back(g);
  }
  return grains;
}

void write_grain_state_csv(const std::string& path, const GrainState& s, double length) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path);
  std::fputs("x,y,radius,vx,vy,w\n", f);
  for (std::size_t i = 0; i < s.size(); ++i) {
    double x = std::fmod(s.x[i], length);
    if (x < 0) x += length;
    std::fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", x, s.y[i], s.radius[i], s.vx[i],
                 s.vy[i], s.w[i]);
  }
  if (std::fclose(f) != 0) throw std::runtime_error("writing " + path + " failed");
}

}  // namespace granlab
