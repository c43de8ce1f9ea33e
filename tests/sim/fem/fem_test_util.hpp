#pragma once
// Helpers shared by the FEM tests: benchmark geometries built in code.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <vector>

#include "papercraft/sim/fem/mesh.hpp"
#include "papercraft/sim/fem/shell_analysis.hpp"
#include "papercraft/sim/fem/shell_model.hpp"

namespace papercraft::sim::fem::test {

/// Printer paper as in the paper (§5.3: E = 2.3 GPa) with the nominal 100 µm, 80 g/m²
/// (docs/physics.md), ν = 0.3 (docs/references.md).
inline ShellMaterial printer_paper(double poisson = 0.3) {
  ShellMaterial m;
  m.young_modulus_pa = 2.3e9;
  m.poisson_ratio = poisson;
  m.thickness_m = 1.0e-4;
  m.density_kg_m3 = 800.0;  // 80 g/m² / 100 µm
  return m;
}

/// A grid mesh of [0,1]² mapped through `map`.
inline TriangleMesh mapped_grid(int nx, int ny,
                                const std::function<Eigen::Vector3d(double, double)>& map,
                                GridDiagonal diagonal = GridDiagonal::Alternating) {
  TriangleMesh m = unit_square_grid(nx, ny, diagonal);
  for (Eigen::Vector3d& v : m.vertices) v = map(v.x(), v.y());
  return m;
}

inline bool near(double a, double b, double tol = 1e-9) { return std::abs(a - b) <= tol; }

}  // namespace papercraft::sim::fem::test

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace papercraft::sim::fem::test {

/// A scratch directory for this test process (removed when the process ends).
inline std::filesystem::path scratch_dir(const std::string& name) {
  namespace fs = std::filesystem;
  static const fs::path root =
      fs::temp_directory_path() / ("papercraft-fem-test-" + std::to_string(::getpid()));
  struct Cleanup {
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(root, ec);
    }
  };
  static Cleanup cleanup;
  const fs::path dir = root / name;
  fs::create_directories(dir);
  return dir;
}

}  // namespace papercraft::sim::fem::test
