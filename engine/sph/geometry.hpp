#pragma once
/// @file geometry.hpp
/// @brief The two geometries the solver runs: full 3d, or rings on the r-z half-plane.
namespace crater {

enum class Geometry { ThreeD, RZ };

}  // namespace crater
