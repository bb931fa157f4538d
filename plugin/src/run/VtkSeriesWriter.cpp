#include "flexmech/run/VtkSeriesWriter.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace flexmech {
namespace {

// A frame or index that did not reach the disk (full, not writable) is an error,
// not a silently missing file.
void requireWritten(std::ofstream& out, const std::filesystem::path& path) {
  out.flush();
  if (!out) throw std::runtime_error("VTK output: cannot write " + path.string() + ": " + std::strerror(errno));
}

}  // namespace

VtkSeriesWriter::VtkSeriesWriter(std::string directory, std::string stem)
    : directory_(std::move(directory)), stem_(std::move(stem)) {
  std::filesystem::create_directories(directory_);
}

void VtkSeriesWriter::addPolyline(Polyline line) {
  if (line.points.size() < 2)
    throw std::invalid_argument("VTK output: polyline '" + line.name + "' needs at least two points");
  lines_.push_back(std::move(line));
}

void VtkSeriesWriter::setReference(const SimTK::State& state) {
  reference_.clear();
  for (const Polyline& l : lines_)
    for (std::size_t k = 0; k < l.points.size(); ++k)
      reference_.push_back(l.points[k].first.findStationLocationInGround(state, l.calcPointInBody(state, k)));
}

void VtkSeriesWriter::writeFrame(const SimTK::State& state) {
  if (reference_.empty()) setReference(state);
  std::vector<SimTK::Vec3> p_GP;
  for (const Polyline& l : lines_)
    for (std::size_t k = 0; k < l.points.size(); ++k)
      p_GP.push_back(l.points[k].first.findStationLocationInGround(state, l.calcPointInBody(state, k)));
  char name[64];
  std::snprintf(name, sizeof name, "_%05d.vtp", getNumFrames());
  const std::filesystem::path path = std::filesystem::path(directory_) / (stem_ + name);
  std::ofstream out(path);
  out.precision(12);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "<PolyData>\n<Piece NumberOfPoints=\"" << p_GP.size() << "\" NumberOfLines=\"" << lines_.size() << "\">\n"
      << "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const SimTK::Vec3& p : p_GP) out << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  out << "</DataArray></Points>\n<PointData Vectors=\"displacement\">\n"
      << "<DataArray type=\"Float64\" Name=\"displacement\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (size_t i = 0; i < p_GP.size(); ++i) {
    const SimTK::Vec3 d = p_GP[i] - reference_[i];
    out << d[0] << ' ' << d[1] << ' ' << d[2] << '\n';
  }
  // The elastic deflection alone, from each body's rigid reference motion
  // (BodyPolyline::calcElasticInGround); pictures magnify this one.
  out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"elastic\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  size_t point = 0;
  for (const Polyline& l : lines_)
    for (std::size_t k = 0; k < l.points.size(); ++k, ++point) {
      const SimTK::Vec3 e = l.hasElasticReference() ? l.calcElasticInGround(state, k) : p_GP[point] - reference_[point];
      out << e[0] << ' ' << e[1] << ' ' << e[2] << '\n';
    }
  out << "</DataArray></PointData>\n<Lines>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  size_t index = 0;
  for (const Polyline& l : lines_) {
    for (size_t k = 0; k < l.points.size(); ++k) out << index++ << ' ';
    out << '\n';
  }
  out << "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  size_t offset = 0;
  for (const Polyline& l : lines_) out << (offset += l.points.size()) << ' ';
  out << "\n</DataArray>\n</Lines>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  requireWritten(out, path);
  times_.push_back(state.getTime());
}

void VtkSeriesWriter::writeIndex() const {
  const std::filesystem::path path = std::filesystem::path(directory_) / (stem_ + ".pvd");
  std::ofstream out(path);
  out.precision(12);
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (size_t i = 0; i < times_.size(); ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "_%05zu.vtp", i);
    out << "<DataSet timestep=\"" << times_[i] << "\" file=\"" << stem_ << name << "\"/>\n";
  }
  out << "</Collection>\n</VTKFile>\n";
  requireWritten(out, path);
}

}  // namespace flexmech
