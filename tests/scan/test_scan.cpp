// Scans measured against their reference (scan/scan.hpp) on synthetic scans (labelled synthetic:
// made here from the reference with a known motion, offset and seeded noise): the alignment
// recovers the motion, the distances match the offset; the readers of every format, and bad input.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <string>

#include "papercraft/common/errors.hpp"
#include "papercraft/fab/fabricate.hpp"
#include "papercraft/scan/scan.hpp"
#include "papercraft/scan/scan_report.hpp"

namespace {

using namespace papercraft;
using Eigen::Vector3d;

// A closed triangular prism with no rotational symmetry (a scalene cross-section 0.3 x 0.17 m in
// x-z, 0.2 m long in y), wound outward.
scan::Reference prism() {
  scan::Reference ref;
  ref.source = "prism";
  const double y = 0.2;
  for (double at : {0.0, y}) {
    ref.vertices_m.emplace_back(0.0, at, 0.0);
    ref.vertices_m.emplace_back(0.3, at, 0.0);
    ref.vertices_m.emplace_back(0.08, at, 0.17);
  }
  ref.triangles = {{0, 1, 2}, {3, 5, 4}};
  for (const auto& [i, j] : {std::pair{0, 1}, std::pair{1, 2}, std::pair{2, 0}}) {
    ref.triangles.push_back({i, j + 3, j});
    ref.triangles.push_back({i, i + 3, j + 3});
  }
  ref.triangle_model.assign(ref.triangles.size(), 0);
  ref.model_names = {"prism"};
  ref.model_components = {{}};
  return ref;
}

double signed_volume(const scan::Reference& ref) {
  double v = 0.0;
  for (const auto& t : ref.triangles) {
    v += ref.vertices_m[static_cast<std::size_t>(t[0])].dot(
             ref.vertices_m[static_cast<std::size_t>(t[1])].cross(ref.vertices_m[static_cast<std::size_t>(t[2])])) / 6.0;
  }
  return v;
}

struct Motion {
  Eigen::Matrix3d rotation;
  Vector3d translation;
  double scale = 1.0;
  Vector3d apply(const Vector3d& p) const { return scale * (rotation * p) + translation; }
};

Motion known_motion() {
  return {Eigen::AngleAxisd(35.0 * std::numbers::pi / 180.0, Vector3d(1.0, 2.0, 3.0).normalized()).toRotationMatrix(),
          Vector3d(0.12, -0.05, 0.3)};
}

void move(scan::ScanData& scan, const Motion& m) {
  for (Vector3d& p : scan.points_m) p = m.apply(p);
}

Vector3d fitted(const scan::ScanReport& r, const Vector3d& p) {
  return r.transform.topLeftCorner<3, 3>() * p + r.transform.topRightCorner<3, 1>();
}

/// The largest distance between a reference vertex and the fitted transform's image of where the
/// motion put it: zero for an exact recovery.
double recovery_error_m(const scan::ScanReport& r, const scan::Reference& ref, const Motion& m) {
  double worst = 0.0;
  for (const Vector3d& v : ref.vertices_m) worst = std::max(worst, (fitted(r, m.apply(v)) - v).norm());
  return worst;
}

scan::ScanOptions quiet() {
  scan::ScanOptions o;
  o.reference_samples = 20000;
  return o;
}

TEST(ScanAlign, SyntheticPrismRecoversAKnownMotionAndTheNormalOffset) {
  const scan::Reference ref = prism();
  ASSERT_GT(signed_volume(ref), 0.0) << "wound outward";
  // Synthetic: 40,000 points 1 mm outside the surface along its normals, 0.2 mm Gaussian noise per
  // axis (seed 7), then rotated 35 degrees about (1, 2, 3) and moved (120, -50, 300) mm.
  const double offset = 0.001, noise = 0.0002;
  scan::ScanData scan = scan::synthetic_scan(ref, 40000, offset, noise, 7);
  const Motion m = known_motion();
  move(scan, m);
  const scan::ScanReport r = scan::measure_scan(scan, ref, quiet());
  ASSERT_TRUE(r.measured()) << r.reason;
  EXPECT_EQ(r.coarse_start, "principal axes");
  // The motion recovered: every corner of the prism back within 0.1 mm (the box is 0.42 m
  // across). An offset along the normals of a closed surface pulls no way on average (the sum of
  // n dA and of p x n dA vanish), but 20,000 random ICP points leave the faces' shares off by
  // about 1/sqrt(N): that moves the fit by about 0.05 mm here (0.0513 mm measured).
  EXPECT_LT(recovery_error_m(r, ref, m), 1e-4);
  EXPECT_DOUBLE_EQ(r.scale, 1.0);
  // The distances are the offset: |1 mm + N(0, 0.2 mm) along the normal| has mean 1 mm and RMS
  // sqrt(1 + 0.04) mm (the noise along the face does not change the distance); 2 % tolerance.
  EXPECT_NEAR(r.scan_to_reference.mean_m, offset, 0.02 * offset);
  EXPECT_NEAR(r.scan_to_reference.rms_m, std::sqrt(offset * offset + noise * noise), 0.02 * offset);
  EXPECT_NEAR(r.mean_signed_m, offset, 0.02 * offset) << "outside: the front of the faces";
  // 95th percentile of 1 + 0.2 N(0, 1) mm: 1 + 0.2 x 1.645 mm.
  EXPECT_NEAR(r.scan_to_reference.p95_m, offset + 1.645 * noise, 0.05 * offset);
  EXPECT_GT(r.scan_to_reference.max_m, r.scan_to_reference.p95_m);
  // PMP's exact scan -> reference maximum is ours; the Hausdorff distance covers both ways.
  EXPECT_NEAR(r.hausdorff_scan_to_reference_m, r.scan_to_reference.max_m, 1e-12);
  EXPECT_GE(r.hausdorff_m, r.hausdorff_scan_to_reference_m);
  // Reference -> scan: the surface's samples lie about the offset from the nearest scan point.
  EXPECT_GT(r.reference_to_scan.mean_m, 0.8 * offset);
  EXPECT_LT(r.reference_to_scan.mean_m, 3.0 * offset);
  ASSERT_EQ(r.models.size(), 1u);
  EXPECT_TRUE(r.models[0].covered);
  EXPECT_NEAR(r.models[0].scan_to_reference.rms_m, r.scan_to_reference.rms_m, 1e-15);
}

TEST(ScanAlign, SyntheticScanIsTheSameForAnyThreadCount) {
  const scan::Reference ref = prism();
  scan::ScanData scan = scan::synthetic_scan(ref, 20000, 0.0005, 0.0001, 3);
  move(scan, known_motion());
  scan::ScanOptions one = quiet(), four = quiet();
  one.threads = 1;
  four.threads = 4;
  const scan::ScanReport a = scan::measure_scan(scan, ref, one), b = scan::measure_scan(scan, ref, four);
  EXPECT_EQ(a.transform, b.transform);
  EXPECT_EQ(a.distance_m, b.distance_m);
  EXPECT_EQ(scan::scan_json(a, {}).dump(), scan::scan_json(b, {}).dump());
}

TEST(ScanAlign, ScaleFreeRecoversAUniformScale) {
  const scan::Reference ref = prism();
  // Synthetic: printed at 0.8 of the size, no offset, 0.1 mm noise.
  scan::ScanData scan = scan::synthetic_scan(ref, 30000, 0.0, 0.0001, 11);
  Motion m = known_motion();
  m.scale = 0.8;
  move(scan, m);
  scan::ScanOptions o = quiet();
  o.scale_free = true;
  const scan::ScanReport r = scan::measure_scan(scan, ref, o);
  ASSERT_TRUE(r.measured()) << r.reason;
  EXPECT_NEAR(r.scale, 1.25, 1e-3);
  EXPECT_LT(recovery_error_m(r, ref, m), 1e-4);
  EXPECT_LT(r.scan_to_reference.rms_m, 0.00015);
}

TEST(ScanAlign, LandmarksGiveTheCoarseStart) {
  const scan::Reference ref = prism();
  scan::ScanData scan = scan::synthetic_scan(ref, 20000, 0.0, 0.0001, 5);
  const Motion m = known_motion();
  move(scan, m);
  scan::ScanOptions o = quiet();
  // Four corners picked by hand, each off by up to 2 mm.
  for (int v : {0, 1, 2, 4}) {
    const Vector3d jitter = 0.002 * Vector3d(std::sin(v + 1.0), std::cos(v + 2.0), std::sin(3.0 * v));
    o.landmarks.push_back({m.apply(ref.vertices_m[static_cast<std::size_t>(v)]) + jitter, ref.vertices_m[static_cast<std::size_t>(v)]});
  }
  const scan::ScanReport r = scan::measure_scan(scan, ref, o);
  ASSERT_TRUE(r.measured()) << r.reason;
  EXPECT_EQ(r.coarse_start, "landmarks");
  EXPECT_LT(recovery_error_m(r, ref, m), 5e-5);
  // Landmarks on one line are refused.
  o.landmarks = {{Vector3d(0, 0, 0), Vector3d(0, 0, 0)}, {Vector3d(1, 0, 0), Vector3d(1, 0, 0)}, {Vector3d(2, 0, 0), Vector3d(2, 0, 0)}};
  EXPECT_THROW(scan::measure_scan(scan, ref, o), InputError);
}

TEST(ScanAlign, NoOverlapFailsWithAReasonAndNoFigures) {
  const scan::Reference ref = prism();
  // Synthetic: a sphere of 1,000 points, 2 m across, around the prism: nothing of it is the prism.
  scan::ScanData sphere;
  sphere.source = "sphere";
  for (int k = 0; k < 1000; ++k) {
    const double z = -1.0 + (2.0 * k + 1.0) / 1000.0, phi = k * std::numbers::pi * (3.0 - std::sqrt(5.0));
    sphere.points_m.emplace_back(std::sqrt(1.0 - z * z) * std::cos(phi), std::sqrt(1.0 - z * z) * std::sin(phi), z);
  }
  const scan::ScanReport r = scan::measure_scan(sphere, ref, quiet());
  EXPECT_EQ(r.status, scan::ScanReport::Status::NotAligned);
  EXPECT_NE(r.reason.find("does not overlap the reference"), std::string::npos) << r.reason;
  const scan::Json j = scan::scan_json(r, {});
  EXPECT_EQ(j["status"], "not_aligned");
  EXPECT_TRUE(j["rms_mm"].is_null());
  EXPECT_TRUE(j["hausdorff_mm"].is_null());
  // The prism's own scan taken as registered, but 5 m away: no overlap either.
  scan::ScanData far = scan::synthetic_scan(ref, 5000, 0.0, 0.0, 2);
  for (Vector3d& p : far.points_m) p.x() += 5.0;
  scan::ScanOptions o = quiet();
  o.align = false;
  EXPECT_EQ(scan::measure_scan(far, ref, o).status, scan::ScanReport::Status::NotAligned);
}

TEST(ScanAlign, SyntheticStageSetScanIsAlignedPerModel) {
  const fab::LoadedScene loaded = fab::load_for_fabrication(std::string(PAPERCRAFT_SOURCE_DIR) + "/data/scenes/stage_set.json");
  const scan::Reference ref = scan::reference_from_fab_scene(loaded.fab, "stage_set.json");
  ASSERT_GE(ref.model_names.size(), 3u);
  // Synthetic: 100,000 points on the stage set with 0.3 mm noise, moved by the known motion.
  scan::ScanData scan = scan::synthetic_scan(ref, 100000, 0.0, 0.0003, 4);
  const Motion m = known_motion();
  move(scan, m);
  const scan::ScanReport r = scan::measure_scan(scan, ref, quiet());
  ASSERT_TRUE(r.measured()) << r.reason;
  EXPECT_LT(recovery_error_m(r, ref, m), 1e-4);
  // Noise of 0.3 mm per axis: the distance is |N(0, 0.3 mm)| along the normal, RMS 0.3 mm.
  EXPECT_NEAR(r.scan_to_reference.rms_m, 0.0003, 0.00003);
  for (const scan::ModelFigures& f : r.models) {
    EXPECT_TRUE(f.covered) << f.name;
    EXPECT_NEAR(f.scan_to_reference.rms_m, 0.0003, 0.00005) << f.name;
  }
}

// --- reading --------------------------------------------------------------------------------

TEST(ScanIo, ReadsEveryFormatInItsUnits) {
  const scan::ScanData xyz = scan::parse_scan("# points\n1 2 3\n4,5,6 0 0 1\n\n", scan::ScanFormat::Xyz, scan::Units::Millimetre, "a.xyz");
  ASSERT_EQ(xyz.points_m.size(), 2u);
  EXPECT_FALSE(xyz.is_mesh());
  EXPECT_EQ(xyz.points_m[1], Vector3d(0.004, 0.005, 0.006));
  const scan::ScanData ply = scan::parse_scan("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                                              "property float z\nend_header\n1 0 0\n0 2 0\n",
                                              scan::ScanFormat::Ply, scan::Units::Inch, "p.ply");
  ASSERT_EQ(ply.points_m.size(), 2u);
  EXPECT_NEAR(ply.points_m[1].y(), 2 * 0.0254, 1e-15);
  const scan::ScanData obj = scan::parse_scan("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n", scan::ScanFormat::Obj,
                                              scan::Units::Centimetre, "q.obj");
  EXPECT_EQ(obj.triangles.size(), 2u);
  EXPECT_EQ(obj.points_m[2], Vector3d(0.01, 0.01, 0.0));
  const scan::ScanData stl = scan::parse_scan(
      "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
      "facet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid s\n",
      scan::ScanFormat::Stl, scan::Units::Metre, "s.stl");
  EXPECT_EQ(stl.triangles.size(), 2u);
  EXPECT_EQ(stl.points_m.size(), 4u) << "STL corners welded";
  // Binary little-endian PLY point cloud.
  std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty double x\nproperty double y\nproperty double z\nend_header\n";
  for (double v : {1.5, -2.0, 3.25}) bin.append(reinterpret_cast<const char*>(&v), sizeof v);
  const scan::ScanData b = scan::parse_scan(bin, scan::ScanFormat::Ply, scan::Units::Metre, "b.ply");
  ASSERT_EQ(b.points_m.size(), 1u);
  EXPECT_EQ(b.points_m[0], Vector3d(1.5, -2.0, 3.25));
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ScanIo, BadInputIsNamed) {
  EXPECT_NE(message_of([] { scan::parse_units("furlong"); }).find("unknown units"), std::string::npos);
  EXPECT_NE(message_of([] { scan::parse_scan("  \n", scan::ScanFormat::Xyz, scan::Units::Metre, "e.xyz"); }).find("e.xyz: the file is empty"),
            std::string::npos);
  EXPECT_NE(message_of([] { scan::parse_scan("", scan::ScanFormat::Ply, scan::Units::Metre, "e.ply"); }).find("e.ply: the file is empty"),
            std::string::npos);
  const std::string ply = message_of([] {
    scan::parse_scan("ply\nformat ascii 1.0\nelement vertex 1\nproperty flaot x\nend_header\n1\n", scan::ScanFormat::Ply,
                     scan::Units::Metre, "bad.ply");
  });
  EXPECT_NE(ply.find("bad.ply:4"), std::string::npos) << ply;
  const std::string xyz = message_of([] { scan::parse_scan("1 2 3\n4 five 6\n", scan::ScanFormat::Xyz, scan::Units::Metre, "b.xyz"); });
  EXPECT_NE(xyz.find("b.xyz:2: 'five' is not a finite number"), std::string::npos) << xyz;
  const std::string short_line = message_of([] { scan::parse_scan("1 2\n", scan::ScanFormat::Xyz, scan::Units::Metre, "c.xyz"); });
  EXPECT_NE(short_line.find("c.xyz:1"), std::string::npos) << short_line;
  EXPECT_NE(message_of([] { scan::scan_format_of("scan.las"); }).find("unknown scan format"), std::string::npos);
  const std::string lm = message_of([] { scan::parse_landmarks("1 2 3 4 5 6\n1 2 3\n", scan::Units::Metre, scan::Units::Metre, "l.txt"); });
  EXPECT_NE(lm.find("l.txt:2"), std::string::npos) << lm;
  scan::ScanOptions o;
  o.min_overlap = 1.5;
  EXPECT_THROW(o.validate(), InputError);
}

TEST(ScanReportFiles, HtmlEmbedsItsFiguresAndBase64IsStandard) {
  EXPECT_EQ(scan::base64("Man"), "TWFu");
  EXPECT_EQ(scan::base64("Ma"), "TWE=");
  EXPECT_EQ(scan::base64("M"), "TQ==");
  const scan::Reference ref = prism();
  const scan::ScanData scan = scan::synthetic_scan(ref, 5000, 0.0005, 0.0, 9);
  scan::ScanOptions o = quiet();
  o.align = false;
  const scan::ScanReport r = scan::measure_scan(scan, ref, o);
  ASSERT_TRUE(r.measured());
  EXPECT_NEAR(r.scan_to_reference.max_m, 0.0005, 1e-9) << "no noise: every point 0.5 mm out";
  const std::string html = scan::scan_html(r, {}, "PNGBYTES");
  EXPECT_NE(html.find("data:image/svg+xml;base64,"), std::string::npos);
  EXPECT_NE(html.find("data:image/png;base64," + scan::base64("PNGBYTES")), std::string::npos);
  const scan::Json j = scan::scan_json(r, {});
  EXPECT_NEAR(j["max_mm"].get<double>(), 0.5, 1e-6);
  EXPECT_EQ(j["transform"].size(), 4u);
  EXPECT_NE(scan::scan_markdown(r, {}).find("| prism | yes |"), std::string::npos);
}

}  // namespace
