// Paper types: the shipped reference types, lookup by name and path, round trip, and every
// error path naming the file and the JSON pointer.

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/sim/paper_type.hpp"

namespace papercraft::sim {
namespace {
namespace fs = std::filesystem;

const fs::path kPapers = fs::path(PAPERCRAFT_SOURCE_DIR) / "data" / "papers";

std::string valid_text() { return read_text_file(kPapers / "printer-80gsm.json"); }

// Expects parse_paper_type to throw an InputError whose message contains every fragment.
void expect_error(const std::string& text, std::initializer_list<std::string> fragments) {
  try {
    parse_paper_type(text, "bad.json");
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("bad.json", 0), 0u) << what;
    for (const auto& f : fragments) EXPECT_NE(what.find(f), std::string::npos) << what;
  }
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "fixture does not contain " << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

TEST(PaperType, ReferenceTypesFromThePaper) {
  const PaperType printer = resolve_paper_type("printer-80gsm", {kPapers});
  EXPECT_EQ(printer.name, "printer-80gsm");
  EXPECT_DOUBLE_EQ(printer.young_modulus_bending_pa.value, 2.3e9);  // PaperCraft3D §5.3
  EXPECT_NE(printer.young_modulus_bending_pa.source.find("PaperCraft3D"), std::string::npos);
  EXPECT_NE(printer.young_modulus_bending_pa.source.find("5.3"), std::string::npos);
  EXPECT_DOUBLE_EQ(printer.grammage_kg_m2.value, 0.080);
  EXPECT_DOUBLE_EQ(printer.thickness_m.value, 1e-4);
  EXPECT_NEAR(printer.density_or_derived_kg_m3(), 800.0, 1e-9);

  const PaperType photo = resolve_paper_type("photo-paper", {kPapers});
  EXPECT_DOUBLE_EQ(photo.young_modulus_bending_pa.value, 1.5e9);  // PaperCraft3D §5.3
  EXPECT_NE(photo.young_modulus_bending_pa.source.find("PaperCraft3D"), std::string::npos);
  EXPECT_NEAR(photo.density_or_derived_kg_m3(), 1000.0, 1e-9);

  // Every value of every shipped type names a source and a date.
  for (const auto& name : available_paper_types({kPapers})) {
    const PaperType p = resolve_paper_type(name, {kPapers});
    for (const SourcedValue* v : {&p.grammage_kg_m2, &p.thickness_m, &p.young_modulus_bending_pa}) {
      EXPECT_FALSE(v->source.empty()) << name;
      EXPECT_FALSE(v->date.empty()) << name;
    }
  }
}

TEST(PaperType, DefaultSearchPathFindsTheSourceTree) {
  // Without the environment overrides, the build points at the source tree's data/papers.
  if (std::getenv("PAPERCRAFT_PAPERS_DIR") || std::getenv("PAPERCRAFT_DATA_DIR"))
    GTEST_SKIP() << "environment overrides the default search path";
  EXPECT_EQ(resolve_paper_type("photo-paper").name, "photo-paper");
  const auto names = available_paper_types();
  EXPECT_NE(std::find(names.begin(), names.end(), "printer-80gsm"), names.end());
}

TEST(PaperType, LookupByPathAndDirectionFallback) {
  const PaperType p = resolve_paper_type((kPapers / "printer-80gsm.json").string());
  EXPECT_EQ(p.name, "printer-80gsm");
  // No MD/CD values: both directions use the effective bending modulus.
  EXPECT_DOUBLE_EQ(p.young_modulus_pa(GrainDirection::Machine), 2.3e9);
  EXPECT_DOUBLE_EQ(p.young_modulus_pa(GrainDirection::Cross), 2.3e9);
  PaperType q = p;
  q.young_modulus_md_pa = SourcedValue{3e9, 0, "test", "2020", ""};
  EXPECT_DOUBLE_EQ(q.young_modulus_pa(GrainDirection::Machine), 3e9);
  EXPECT_DOUBLE_EQ(q.young_modulus_pa(GrainDirection::Cross), 2.3e9);
  const SheetStiffness s = q.sheet(GrainDirection::Machine);
  EXPECT_NEAR(s.bending_stiffness_n_m, 3e9 * 1e-12 / 12, 1e-18);
}

TEST(PaperType, RoundTripIsByteStable) {
  const PaperType p = parse_paper_type(valid_text(), "printer");
  const std::string once = paper_type_to_json(p);
  const PaperType again = parse_paper_type(once, "again");
  EXPECT_EQ(paper_type_to_json(again), once);
  EXPECT_DOUBLE_EQ(again.thickness_m.uncertainty, p.thickness_m.uncertainty);
  EXPECT_EQ(again.poisson_ratio_md_cd->source, p.poisson_ratio_md_cd->source);
}

TEST(PaperType, ErrorsNameTheFieldAndTheProblem) {
  const std::string ok = valid_text();
  expect_error(replace(ok, "\"thickness_m\"", "\"thickness_mm\""),
               {"/thickness_mm", "unknown key"});
  expect_error(replace(ok, "\"value\": 2.3e9", "\"value\": -2.3e9"),
               {"/young_modulus_pa/bending/value", "must lie in"});
  expect_error(replace(ok, "\"value\": 1.0e-4", "\"value\": \"thin\""),
               {"/thickness_m/value", "must be a number"});
  expect_error(replace(ok, "\"date\": \"2019\"", "\"date\": \"May 2019\""),
               {"/young_modulus_pa/bending/date", "ISO 8601"});
  expect_error(replace(ok, "\"name\": \"printer-80gsm\"", "\"name\": \"Printer Paper\""),
               {"/name", "[a-z0-9]"});
  expect_error(replace(ok, "\"format_version\": 1", "\"format_version\": 2"),
               {"/format_version", "unsupported version"});
  expect_error("{\n  \"format\": \"papercraft.paper-type\",\n  \"name\": oops\n}",
               {"bad.json:3:", "invalid JSON"});
  expect_error("[1, 2]", {"top level must be a JSON object"});
  // A missing thickness.
  std::string no_thickness = ok;
  const auto start = no_thickness.find("  \"thickness_m\"");
  const auto end = no_thickness.find("  \"young_modulus_pa\"");
  no_thickness.erase(start, end - start);
  expect_error(no_thickness, {"/thickness_m", "missing (required)"});
  // A density that contradicts grammage / thickness (80 g/m² / 100 µm = 800 kg/m³).
  expect_error(replace(ok, "\"young_modulus_pa\": {",
                       "\"density_kg_m3\": {\"value\": 1000, \"source\": \"x\", \"date\": "
                       "\"2020\"},\n  \"young_modulus_pa\": {"),
               {"/density_kg_m3/value", "disagrees with grammage / thickness"});
  // A value without its source.
  expect_error(replace(ok, "\"source\": \"Paczkowski", "\"sourc\": \"Paczkowski"),
               {"/young_modulus_pa/bending/sourc", "unknown key"});
}

TEST(PaperType, LookupErrors) {
  try {
    resolve_paper_type("no-such-paper", {kPapers});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("not found"), std::string::npos) << what;
    EXPECT_NE(what.find("printer-80gsm"), std::string::npos) << what;  // lists the known ones
  }
  EXPECT_THROW(resolve_paper_type("Bad Name", {kPapers}), InputError);
  try {
    resolve_paper_type("/nonexistent/dir/x.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/x.json"), std::string::npos);
  }
  // A file whose "name" differs from the name it is looked up by.
  const fs::path dir = fs::temp_directory_path() / ("papercraft-paper-test-" +
                                                     std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    std::ofstream(dir / "alias.json") << valid_text();
  }
  try {
    resolve_paper_type("alias", {dir});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/name"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace papercraft::sim

// Found by fuzz_paper_type (tests/fuzz): a number beyond a double's range was nlohmann's exception
// (exit 1, no file named); now it is an InputError naming the file.
TEST(PaperType, NumberBeyondADoubleIsAnInputErrorNamingTheFile) {
  for (const char* name : {"number-overflow.json", "number-overflow-grammage.json"}) {
    const std::filesystem::path file = std::filesystem::path(PAPERCRAFT_SOURCE_DIR) / "tests/data/paper_types" / name;
    try {
      papercraft::sim::parse_paper_type(papercraft::read_text_file(file), file.string());
      ADD_FAILURE() << name << " was accepted";
    } catch (const papercraft::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("number overflow"), std::string::npos) << e.what();
    }
  }
}
