#include "io/vtk_writer.hpp"

#include <cmath>
#include <fstream>
#include <type_traits>

namespace crater {

namespace {

template <class T>
void writeArray(std::ofstream& o, const char* name, const std::vector<T>& a) {
  if constexpr (std::is_same_v<T, Vec3>) {
    o << "<DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const Vec3& q : a) o << q.x() << ' ' << q.y() << ' ' << q.z() << '\n';
  } else {
    o << "<DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
    for (const T& q : a) o << double(q) << '\n';
  }
  o << "</DataArray>\n";
}

}  // namespace

void writeVtu(const std::string& file, const Particles& P, const EosState& eos, double t) {
  std::ofstream o(file);
  const size_t n = P.size();
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << "<UnstructuredGrid>\n<FieldData><DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\">" << t
    << "</DataArray></FieldData>\n<Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n << "\">\n";
  o.precision(9);
  o << "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (size_t i = 0; i < n; ++i) o << P.x[i].x() << ' ' << P.x[i].y() << ' ' << P.x[i].z() << '\n';
  o << "</DataArray></Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (size_t i = 0; i < n; ++i) o << i << '\n';
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (size_t i = 0; i < n; ++i) o << i + 1 << '\n';
  o << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (size_t i = 0; i < n; ++i) o << "1\n";
  o << "</DataArray>\n</Cells>\n<PointData>\n";
  // The registry's fields that have a snapshot name (rz: mass is the whole ring's), then the
  // derived pressure and sqrt(J2).
  P.forEachField([&](size_t k, const auto& a) {
    using T = typename std::decay_t<decltype(a)>::value_type;
    if constexpr (!std::is_same_v<T, Mat3>)
      if (Particles::kVtkNames[k]) writeArray(o, Particles::kVtkNames[k], a);
  });
  std::vector<double> p(n, 0.0), j2(n);
  for (size_t i = 0; i < n; ++i) {
    if (i < eos.p.size()) p[i] = eos.p[i];
    j2[i] = std::sqrt(0.5 * P.S[i].cwiseProduct(P.S[i]).sum());
  }
  writeArray(o, "pressure", p);
  writeArray(o, "sqrtJ2", j2);
  o << "</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
}

}  // namespace crater
