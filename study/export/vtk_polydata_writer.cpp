#include "study/export/vtk_polydata_writer.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "engine/common/input_error.hpp"

namespace tkasim::study {
namespace {

// XML attribute and comment text: no quotes, angle brackets, ampersands or double dashes.
std::string sanitise(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '-' && !out.empty() && out.back() == '-') continue;  // "--" may not be in a comment
    out.push_back((c == '"' || c == '<' || c == '>' || c == '&') ? '_' : c);
  }
  return out;
}

std::string formatNumber(double v) {
  if (!std::isfinite(v)) v = 0;  // VTK's ASCII reader takes no NaN; pictures show 0
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.7g", v);
  return buffer;
}

void writeCells(std::ostream& out, const char* tag, const std::vector<std::vector<int>>& cells) {
  out << "      <" << tag << ">\n";
  out << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& cell : cells) {
    out << "         ";
    for (int i : cell) out << ' ' << i;
    out << '\n';
  }
  out << "        </DataArray>\n";
  out << "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n         ";
  long offset = 0;
  for (const auto& cell : cells) {
    offset += static_cast<long>(cell.size());
    out << ' ' << offset;
  }
  out << "\n        </DataArray>\n";
  out << "      </" << tag << ">\n";
}

std::ofstream openOutput(const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw InputError("cannot write '" + path.string() + "'");
  return out;
}

}  // namespace

int PolyPiece::addPoint(const Vec3& p, const std::vector<double>& values) {
  points.push_back(p);
  std::size_t next = 0;
  for (PointArray& a : point_data)
    for (int c = 0; c < a.components; ++c)
      a.values.push_back(next < values.size() ? values[next++] : 0.0);
  return static_cast<int>(points.size()) - 1;
}

void writeVtp(const std::filesystem::path& path, const std::vector<PolyPiece>& pieces) {
  std::ofstream out = openOutput(path);
  out << "<?xml version=\"1.0\"?>\n";
  out << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n";
  out << "  <PolyData>\n";
  for (const PolyPiece& piece : pieces) {
    for (const PointArray& a : piece.point_data)
      if (a.values.size() != piece.points.size() * static_cast<std::size_t>(a.components))
        throw std::logic_error("writeVtp: array '" + a.name + "' of piece '" + piece.name +
                               "' does not match its points");
    out << "    <!-- " << sanitise(piece.name) << " -->\n";
    out << "    <Piece NumberOfPoints=\"" << piece.points.size() << "\" NumberOfVerts=\""
        << piece.verts.size() << "\" NumberOfLines=\"" << piece.lines.size()
        << "\" NumberOfStrips=\"0\" NumberOfPolys=\"" << piece.polys.size() << "\">\n";
    out << "      <PointData>\n";
    for (const PointArray& a : piece.point_data) {
      out << "        <DataArray type=\"Float32\" Name=\"" << sanitise(a.name)
          << "\" NumberOfComponents=\"" << a.components << "\" format=\"ascii\">\n         ";
      for (double v : a.values) out << ' ' << formatNumber(v);
      out << "\n        </DataArray>\n";
    }
    out << "      </PointData>\n";
    out << "      <Points>\n";
    out << "        <DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const Vec3& p : piece.points)
      out << "          " << formatNumber(p.x()) << ' ' << formatNumber(p.y()) << ' '
          << formatNumber(p.z()) << '\n';
    out << "        </DataArray>\n";
    out << "      </Points>\n";
    writeCells(out, "Verts", piece.verts);
    writeCells(out, "Lines", piece.lines);
    writeCells(out, "Strips", {});
    writeCells(out, "Polys", piece.polys);
    out << "    </Piece>\n";
  }
  out << "  </PolyData>\n";
  out << "</VTKFile>\n";
  if (!out) throw InputError("cannot write '" + path.string() + "'");
}

void writePvd(const std::filesystem::path& path, const std::vector<PvdEntry>& entries) {
  std::ofstream out = openOutput(path);
  out << "<?xml version=\"1.0\"?>\n";
  out << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  out << "  <Collection>\n";
  for (const PvdEntry& e : entries)
    out << "    <DataSet timestep=\"" << formatNumber(e.time) << "\" group=\"\" part=\"0\" file=\""
        << sanitise(e.file) << "\"/>\n";
  out << "  </Collection>\n";
  out << "</VTKFile>\n";
  if (!out) throw InputError("cannot write '" + path.string() + "'");
}

}  // namespace tkasim::study
