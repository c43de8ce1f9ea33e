// The vertex-pair measurement files (accuracy/measurements.hpp, data/measurements/README.md):
// the reader, every kind of bad input with its file, line and column.
#include <gtest/gtest.h>

#include <string>

#include "papercraft/accuracy/measurements.hpp"
#include "papercraft/common/errors.hpp"

namespace papercraft::accuracy {
namespace {

const std::string kHeader =
    "scene,pair,a_component,a_vertex,b_component,b_vertex,virtual_distance,fabricated_distance,uncertainty,units,"
    "measured_by,date,source,provenance\n";

std::string error_of(const std::string& text) {
  try {
    parse_measurement_csv(text, "m.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Measurements, ReadsPointsDistancesUnitsAndProvenance) {
  const MeasurementFile f = parse_measurement_csv(
      "# a comment\n" + kHeader +
          "stage_set,p1,box,3,floor,1,12.5,12.7,0.05,cm,\"Doe, J.\",2027-01-02,notebook p. 4,measured\n"
          "\n"
          "stage_set,p2,box,4,box,5,40,,,mm,nobody,2027,chosen on the scene,virtual-only\n",
      "m.csv");
  EXPECT_EQ(f.comments, std::vector<std::string>{"a comment"});
  ASSERT_EQ(f.pairs.size(), 2u);
  const PairMeasurement& p = f.pairs[0];
  EXPECT_EQ(p.line, 3);
  EXPECT_EQ(p.pair, "p1");
  EXPECT_EQ(p.a.component, "box");
  EXPECT_EQ(p.a.vertex, 3);
  EXPECT_EQ(p.b.text(), "floor vertex 1");
  EXPECT_DOUBLE_EQ(p.virtual_m, 0.125);
  EXPECT_DOUBLE_EQ(*p.fabricated_m, 0.127);
  EXPECT_DOUBLE_EQ(*p.uncertainty_m, 0.0005);
  // Rounding of the values as written: half a unit of the last digit, 0.05 cm.
  EXPECT_DOUBLE_EQ(p.virtual_rounding_m, 0.0005);
  EXPECT_DOUBLE_EQ(p.fabricated_rounding_m, 0.0005);
  EXPECT_EQ(p.measured_by, "Doe, J.");
  EXPECT_EQ(p.provenance, Provenance::Measured);
  const PairMeasurement& q = f.pairs[1];
  EXPECT_EQ(q.provenance, Provenance::VirtualOnly);
  EXPECT_FALSE(q.fabricated_m);
  EXPECT_DOUBLE_EQ(q.virtual_m, 0.04);
  EXPECT_DOUBLE_EQ(q.virtual_rounding_m, 0.0005);  // "40" mm: 0.5 mm
}

TEST(Measurements, MaterialPointsAndUnlocatedPairs) {
  const MeasurementFile f = parse_measurement_csv(
      "scene,pair,a_component,a_material_u,a_material_v,virtual_distance,fabricated_distance,units,measured_by,"
      "date,source,provenance\n"
      "s,x,wall,10,20,5,5.1,mm,me,2027-01,lab,synthetic\n",
      "m.csv");
  ASSERT_EQ(f.pairs.size(), 1u);
  EXPECT_TRUE(f.pairs[0].a.located());
  EXPECT_EQ(f.pairs[0].a.vertex, -1);
  EXPECT_DOUBLE_EQ(f.pairs[0].a.material_m->x(), 0.01);
  EXPECT_DOUBLE_EQ(f.pairs[0].a.material_m->y(), 0.02);
  EXPECT_FALSE(f.pairs[0].b.located());
  EXPECT_EQ(f.pairs[0].b.text(), "unlocated");
}

TEST(Measurements, BadInputNamesFileLineAndColumn) {
  const std::string ok_tail = ",cm,me,2027,lab,measured\n";
  // Non-positive distances: the column of the field.
  EXPECT_EQ(error_of(kHeader + "s,p,box,1,box,2,-4,4,0.1" + ok_tail),
            "m.csv:2:17: virtual_distance: must be positive, got -4");
  EXPECT_EQ(error_of(kHeader + "s,p,box,1,box,2,4,0,0.1" + ok_tail),
            "m.csv:2:19: fabricated_distance: must be positive, got 0");
  // Unknown units and provenance.
  EXPECT_EQ(error_of(kHeader + "s,p,box,1,box,2,4,4,0.1,inch,me,2027,lab,measured\n"),
            "m.csv:2:25: units: unknown unit 'inch' (mm, cm or m)");
  EXPECT_EQ(error_of(kHeader + "s,p,box,1,box,2,4,4,0.1,cm,me,2027,lab,guessed\n"),
            "m.csv:2:40: provenance: unknown provenance 'guessed' (measured, published, synthetic or virtual-only)");
  // A number that is not one, a vertex id that is not whole, a vertex without its component.
  EXPECT_EQ(error_of(kHeader + "s,p,box,1,box,2,4,4x,0.1" + ok_tail),
            "m.csv:2:19: fabricated_distance: expected a number, got '4x'");
  EXPECT_EQ(error_of(kHeader + "s,p,box,1.5,box,2,4,4,0.1" + ok_tail),
            "m.csv:2:9: a_vertex: must be a vertex id (a whole number >= 0), got 1.5");
  EXPECT_EQ(error_of(kHeader + "s,p,,1,box,2,4,4,0.1" + ok_tail),
            "m.csv:2:6: a_vertex: a vertex without its component (a_component is empty)");
  EXPECT_EQ(error_of(kHeader + "s,p,box,,box,2,4,4,0.1" + ok_tail),
            "m.csv:2:5: a_component: component 'box' without a vertex or a material point (a_vertex, or "
            "a_material_u and a_material_v)");
  // A missing fabricated distance on a measured row, a fabricated one on a virtual-only row.
  EXPECT_EQ(error_of(kHeader + "s,p,box,1,box,2,4,,0.1" + ok_tail),
            "m.csv:2:19: fabricated_distance: missing value (required)");
  EXPECT_EQ(error_of(kHeader + "s,p,box,1,box,2,4,4,,cm,me,2027,lab,virtual-only\n"),
            "m.csv:2:19: fabricated_distance: a virtual-only row has no fabricated distance (set provenance to what "
            "it is)");
  // Dates, repeated pairs, unknown and missing columns, an empty file.
  EXPECT_EQ(error_of(kHeader + "s,p,box,1,box,2,4,4,0.1,cm,me,27-1-2,lab,measured\n"),
            "m.csv:2:31: date: must be ISO 8601 (YYYY-MM-DD, YYYY-MM or YYYY), got '27-1-2'");
  EXPECT_EQ(error_of(kHeader + "s,p,box,1,box,2,4,4,0.1" + ok_tail + "s,p,box,1,box,3,4,4,0.1" + ok_tail),
            "m.csv:3:3: pair: pair 'p' of scene 's' is already on line 2");
  EXPECT_EQ(error_of("scene,pair,colour\n"),
            "m.csv:1:12: unknown column 'colour' (data/measurements/README.md lists the schema)");
  EXPECT_EQ(error_of("scene,pair,virtual_distance\n"), "m.csv:1:1: missing required column 'fabricated_distance'");
  EXPECT_EQ(error_of(kHeader), "m.csv: no pairs (only a header)");
  EXPECT_EQ(error_of(""), "m.csv: no header line (an empty file?)");
  EXPECT_EQ(error_of(kHeader + "s,\"p" + ok_tail), "m.csv:2:3: unterminated quoted field");
  EXPECT_EQ(error_of(kHeader + "s,p,box,1,box,2,4,4,0.1" + ",cm,me,2027,lab,measured,extra\n"),
            "m.csv:2:49: 15 fields, but the header names 14");
}

TEST(Measurements, ColumnsAndUnits) {
  EXPECT_EQ(measurement_csv_columns().front(), "scene");
  EXPECT_EQ(measurement_csv_columns().size(), 21u);
  EXPECT_DOUBLE_EQ(metres_per_unit("cm"), 0.01);
  EXPECT_THROW(metres_per_unit("ft"), InputError);
}

}  // namespace
}  // namespace papercraft::accuracy
