#pragma once
// Paper types: the material data every command that needs a paper takes by name or by file.
// Stored as JSON in data/papers/<name>.json; every value carries its source and date.
//
// File format (format "papercraft.paper-type", version 1); units are in the key names:
//
//   {
//     "format": "papercraft.paper-type", "format_version": 1,
//     "name": "printer-80gsm",                      // [a-z0-9][a-z0-9._-]*, = file stem
//     "description": "...",
//     "grammage_g_m2":  {"value": 80, "uncertainty": 1, "source": "...", "date": "2019"},
//     "thickness_m":    {"value": 1.0e-4, ...},
//     "density_kg_m3":  {...},                      // optional; must agree with grammage/thickness
//     "young_modulus_pa": {"bending": {...},        // effective bending modulus (Eq. 4); required
//                          "md": {...}, "cd": {...}},  // per direction, where known
//     "poisson_ratio":  {"md_cd": {...}, "cd_md": {...}}   // optional
//   }
//
// "uncertainty" is a standard uncertainty in the value's unit (optional); "source" names the
// paper, standard, textbook or calibration run; "date" is ISO 8601 (YYYY, YYYY-MM or YYYY-MM-DD);
// "note" is an optional remark. Unknown keys are errors (they are usually typos).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "papercraft/sim/cantilever.hpp"

namespace papercraft::sim {

/// Paper grain direction of a strip's long axis.
enum class GrainDirection {
  Machine,  ///< MD: strip cut along the machine direction
  Cross,    ///< CD: across it
};
const char* to_string(GrainDirection direction);  // "MD" / "CD"

/// A value with its provenance.
struct SourcedValue {
  double value = 0.0;
  double uncertainty = 0.0;  ///< standard uncertainty, same unit; 0 = not stated
  std::string source;
  std::string date;
  std::string note;  ///< optional remark (e.g. "nominal value for the grade, not measured")
};

struct PaperType {
  std::string name;
  std::string description;
  SourcedValue grammage_kg_m2;  ///< file: grammage_g_m2
  SourcedValue thickness_m;
  std::optional<SourcedValue> density_kg_m3;
  SourcedValue young_modulus_bending_pa;  ///< effective bending modulus used by Eq. 4
  std::optional<SourcedValue> young_modulus_md_pa;
  std::optional<SourcedValue> young_modulus_cd_pa;
  std::optional<SourcedValue> poisson_ratio_md_cd;
  std::optional<SourcedValue> poisson_ratio_cd_md;

  /// Density from the file, or grammage / thickness.
  double density_or_derived_kg_m3() const;
  /// Modulus for strips along `direction` if known, else the effective bending modulus.
  double young_modulus_pa(std::optional<GrainDirection> direction = std::nullopt) const;
  /// Self-weight cantilever data for Eq. 4 and the elastica.
  SheetStiffness sheet(std::optional<GrainDirection> direction = std::nullopt,
                       double gravity_m_s2 = standard_gravity_m_s2) const;

  /// Throws InputError (where = `where`, e.g. the file name) naming the first bad field.
  void validate(const std::string& where = "paper type") const;
};

/// Parses a paper type from JSON text; `where` (usually the file name) prefixes every error,
/// together with the JSON pointer of the bad field.
PaperType parse_paper_type(const std::string& json_text, const std::string& where);
/// Reads and parses a file; errors name the file.
PaperType load_paper_type_file(const std::filesystem::path& path);
/// Deterministic JSON text (2-space indent, keys in a fixed order, shortest round-trip numbers).
std::string paper_type_to_json(const PaperType& paper);

/// Directories searched for paper types by name: $PAPERCRAFT_PAPERS_DIR if set, else
/// $PAPERCRAFT_DATA_DIR/papers if set, else the source tree's data/papers.
std::vector<std::filesystem::path> default_paper_search_path();

/// `name_or_path` is a file path if it contains a '/' or ends in ".json"; otherwise a name looked
/// up as <dir>/<name>.json in `search_path` (first match). The file's "name" must equal a looked-up
/// name. Unknown names get an error listing the available ones.
PaperType resolve_paper_type(const std::string& name_or_path,
                             const std::vector<std::filesystem::path>& search_path =
                                 default_paper_search_path());

/// A scene's `settings.paper_type`: as resolve_paper_type, with a relative path taken from the
/// scene file's folder and errors placed at "<scene_file>: settings.paper_type".
PaperType resolve_scene_paper_type(const std::string& name_or_path, const std::filesystem::path& scene_file);

/// Names of the paper types in the search path, sorted, without duplicates.
std::vector<std::string> available_paper_types(
    const std::vector<std::filesystem::path>& search_path = default_paper_search_path());

/// True for names of the form [a-z0-9][a-z0-9._-]* (at most 64 characters).
bool is_valid_paper_type_name(const std::string& name);

}  // namespace papercraft::sim
