#pragma once
// The sizes every command accepts and the memory bound they run under (docs/reliability.md,
// "Extreme sizes", has the measurements behind each figure). Within these sizes a command
// finishes in the stated memory; beyond them it refuses early with an InputError naming the
// size and the bound, before the work that would need the memory.

#include <cstddef>
#include <cstdint>
#include <string>

namespace papercraft {

/// Any one input file (a scene, a session, a mesh, a FOLD file): read whole into memory.
inline constexpr std::uintmax_t kMaxInputFileBytes = std::uintmax_t{2} << 30;  // 2 GiB
/// Polygons of a mesh file, and faces of one imported mesh: `import` of 4 million triangles
/// peaked at 5.8 GiB here (1.5 kB a face), so 5 million stay under 8 GiB.
inline constexpr std::size_t kMaxMeshPolygons = 5'000'000;
/// Components of a scene: 4,000 components took 0.5 GiB in `fabricate` and `simulate`.
inline constexpr std::size_t kMaxSceneComponents = 20'000;
/// Faces one unfolding (§6.3) takes: 80,000 faces peaked at 0.74 GiB, a million at 3.5 GiB (still
/// running after 15 minutes).
inline constexpr std::size_t kMaxUnfoldFaces = 1'000'000;
/// Faces of a scene the support search (§5-6.1) takes: its samples and candidates for 40,000 faces
/// peaked at 2.4 GiB here, for 80,000 at 8.3 GiB (it grows faster than the faces).
inline constexpr std::size_t kMaxSupportFaces = 40'000;
/// Faces of the components the shell model meshes (`simulate`): meshing 40,000 faces peaked at
/// 2.5 GiB here, 80,000 at 8.6 GiB (it grows faster than the faces).
inline constexpr std::size_t kMaxShellFaces = 40'000;
/// Nodes of the shell model: its assembly and factorization took about 50 kB a node (20,000
/// faces meshed into 64,000 nodes peaked at 3.5 GiB in all), so 150,000 stay near 8 GiB.
inline constexpr std::size_t kMaxShellNodes = 150'000;

/// InputError "`source`: `count` `what`: more than the `bound` papercraft handles (`why`)" when
/// count > bound; `what` is plural ("polygons").
void check_size(const std::string& source, const std::string& what, std::size_t count,
                std::size_t bound, const std::string& why);

/// The process's memory bound, bytes: PAPERCRAFT_MEMORY_GIB if set (a positive number), else
/// three quarters of the machine's physical memory.
std::uint64_t memory_bound_bytes();

/// Limits the process's address space to memory_bound_bytes(), so that an allocation beyond it
/// fails with std::bad_alloc (reported, nothing written) instead of the kernel's out-of-memory
/// killer ending the process. Not in sanitizer builds (their shadow memory is address space).
/// Returns the bound applied, 0 if none. InputError for a bad PAPERCRAFT_MEMORY_GIB.
std::uint64_t apply_memory_bound();

/// "18 GiB": a memory size for messages.
std::string memory_bound_text(std::uint64_t bytes);

}  // namespace papercraft
