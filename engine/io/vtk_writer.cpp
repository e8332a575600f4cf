#include "io/vtk_writer.hpp"

#include <cmath>
#include <fstream>

namespace crater {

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
  o << "<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (size_t i = 0; i < n; ++i) o << P.v[i].x() << ' ' << P.v[i].y() << ' ' << P.v[i].z() << '\n';
  o << "</DataArray>\n";
  auto scalar = [&](const char* name, auto f) {
    o << "<DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
    for (size_t i = 0; i < n; ++i) o << f(i) << '\n';
    o << "</DataArray>\n";
  };
  scalar("mass", [&](size_t i) { return P.mass[i]; });  // rz: the whole ring's mass
  scalar("density", [&](size_t i) { return P.rho[i]; });
  scalar("pressure", [&](size_t i) { return i < eos.p.size() ? eos.p[i] : 0.0; });
  scalar("sqrtJ2", [&](size_t i) { return std::sqrt(0.5 * P.S[i].cwiseProduct(P.S[i]).sum()); });
  scalar("internal_energy", [&](size_t i) { return P.u[i]; });
  scalar("viscous_heat", [&](size_t i) { return P.u_viscous[i]; });      // the parts of internal_energy
  scalar("deviatoric_work", [&](size_t i) { return P.u_deviatoric[i]; });
  scalar("body", [&](size_t i) { return double(P.body[i]); });
  scalar("fixed", [&](size_t i) { return double(P.fixed[i]); });
  o << "</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
}

}  // namespace crater
