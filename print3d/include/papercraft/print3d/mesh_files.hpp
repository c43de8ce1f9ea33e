#pragma once
// The printable solid as files a printer's software reads: binary STL and 3MF (the 3MF Core
// Specification's minimal package: [Content_Types].xml, _rels/.rels and 3D/3dmodel.model in a
// ZIP archive, stored without compression). Millimetres in both, as slicers expect.

#include <string>

#include "papercraft/print3d/solid.hpp"

namespace papercraft::print3d {

/// Binary STL: an 80-byte header (`header`, cut or padded), the triangle count, then per
/// triangle its normal and three vertices as little-endian float32 in millimetres.
std::string stl_bytes(const SolidMesh& solid, const std::string& header);

/// A 3MF package with one object of the solid, unit millimetre.
std::string threemf_bytes(const SolidMesh& solid, const std::string& name);

/// Reads a binary STL back (tests, round trips): vertices merged when bit-identical.
/// InputError naming `where` if the size does not match the triangle count.
SolidMesh read_binary_stl(const std::string& bytes, const std::string& where);

}  // namespace papercraft::print3d
