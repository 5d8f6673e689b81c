#pragma once
// Sensor points (position + unit normal, ENU world frame, metres) for illuminance and daylight-factor
// studies: read from a CSV `x,y,z,nx,ny,nz` in the scene frame, or generated as a grid over a rectangle or
// over a named surface of a scene, as architects set up work planes.

#include <filesystem>
#include <istream>
#include <string>
#include <vector>

#include "apps/scene_io.hpp"
#include "daylight/conventions.hpp"

namespace apps {

struct Sensor {
  dl::Vec3 position;  ///< [m], world ENU
  dl::Vec3 normal;    ///< unit, world ENU
};

/// Reads `x,y,z,nx,ny,nz` (header row required, scene frame, metres) and converts with
/// dl::world_from_scene(up, north). Normals are normalised; a zero or non-finite one is an error naming the
/// line. Throws dl::InvalidArgument.
std::vector<Sensor> read_sensors_csv(const std::filesystem::path& path, dl::UpAxis up, double north_rad);
/// The same from a stream; `source` names it in messages ("source:line: ...").
std::vector<Sensor> read_sensors_csv(std::istream& in, const std::string& source, dl::UpAxis up, double north_rad);

/// Writes sensors back in the scene frame (the inverse conversion), `x,y,z,nx,ny,nz`.
void write_sensors_csv(const std::filesystem::path& path, const std::vector<Sensor>& sensors, dl::UpAxis up,
                       double north_rad);

/// A horizontal grid facing up over the world rectangle [x0, x1] × [y0, y1] at height z [m], cell centres
/// at spacing s [m]: x = x0 + s/2, x0 + 3s/2, … ≤ x1 (as the reference work planes: 0.25 … 3.75 for [0, 4]
/// at 0.5). Row-major, y outer. spacing > 0 and a non-empty rectangle, else InvalidArgument.
std::vector<Sensor> grid_on_rectangle(double x0_m, double y0_m, double x1_m, double y1_m, double z_m,
                                      double spacing_m);

/// A grid over a named surface: the triangles whose object or material is `surface` and that face up
/// (normal z > 0.5). Cell centres of a spacing grid over their bounding rectangle are kept where a vertical
/// line hits one of those triangles; the sensor sits height_m above the hit, facing up. Throws
/// InvalidArgument when no triangle has that name (listing the names) or no cell falls on the surface.
std::vector<Sensor> grid_on_surface(const Mesh& mesh, const std::string& surface, double height_m,
                                    double spacing_m);

}  // namespace apps
