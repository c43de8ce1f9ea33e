#include <algorithm>
#include <cmath>
#include <set>

#include "papercraft/accuracy/accuracy.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"

namespace papercraft::accuracy {

namespace {

// A limit's tolerance: 0.3 / 10 in binary is 3.0000000000000004 %, which is within 3 %.
constexpr double kWithinSlackPct = 1e-9;

PairError error_of(const PairMeasurement& m, double measured_m, double measured_rounding_m) {
  PairError e;
  e.pair = m.pair;
  e.virtual_m = m.virtual_m;
  e.measured_m = measured_m;
  e.error_m = measured_m - m.virtual_m;
  e.error_pct = 100.0 * e.error_m / m.virtual_m;
  e.abs_error_pct = std::abs(e.error_pct);
  if (m.uncertainty_m) {
    e.uncertainty_pct = 100.0 * std::sqrt(2.0) * *m.uncertainty_m / m.virtual_m;
  } else {
    e.uncertainty_pct = 100.0 * (m.virtual_rounding_m + measured_rounding_m) / m.virtual_m;
    e.uncertainty_from_rounding = true;
  }
  return e;
}

}  // namespace

std::vector<PairError> pair_errors(const MeasurementFile& file, bool printed) {
  std::vector<PairError> out;
  for (const PairMeasurement& m : file.pairs) {
    if (printed && m.printed_m) out.push_back(error_of(m, *m.printed_m, 0.0));
    if (!printed && m.fabricated_m) out.push_back(error_of(m, *m.fabricated_m, m.fabricated_rounding_m));
  }
  return out;
}

ErrorStats error_stats(const std::vector<PairError>& errors) {
  ErrorStats s;
  s.count = static_cast<int>(errors.size());
  if (errors.empty()) return s;
  double sum = 0.0, signed_sum = 0.0;
  for (const PairError& e : errors) {
    sum += e.abs_error_pct;
    signed_sum += e.error_pct;
    if (e.abs_error_pct > s.max_pct || s.max_pair.empty()) {
      s.max_pct = e.abs_error_pct;
      s.max_pair = e.pair;
    }
    s.within_1pct += e.abs_error_pct <= 1.0 + kWithinSlackPct ? 1 : 0;
    s.within_2pct += e.abs_error_pct <= 2.0 + kWithinSlackPct ? 1 : 0;
    s.within_3pct += e.abs_error_pct <= 3.0 + kWithinSlackPct ? 1 : 0;
  }
  const double n = static_cast<double>(errors.size());
  s.mean_pct = sum / n;
  s.mean_signed_pct = signed_sum / n;
  double ss = 0.0;
  for (const PairError& e : errors) ss += (e.abs_error_pct - s.mean_pct) * (e.abs_error_pct - s.mean_pct);
  s.sd_population_pct = std::sqrt(ss / n);
  s.sd_sample_pct = errors.size() > 1 ? std::sqrt(ss / (n - 1.0)) : 0.0;
  return s;
}

AccuracyReport make_report(const MeasurementFile& file) {
  AccuracyReport r;
  r.file = file.file;
  r.comments = file.comments;
  r.rows = file.pairs;
  r.errors = pair_errors(file, false);
  r.stats = error_stats(r.errors);
  r.printed_errors = pair_errors(file, true);
  r.printed_stats = error_stats(r.printed_errors);
  std::vector<std::string> kinds;
  for (const PairMeasurement& m : file.pairs) {
    const std::string k = to_string(m.provenance);
    if (std::find(kinds.begin(), kinds.end(), k) == kinds.end()) kinds.push_back(k);
  }
  for (const std::string& k : kinds) r.provenance += (r.provenance.empty() ? "" : ", ") + k;
  return r;
}

namespace {

Json stats_json(const ErrorStats& s) {
  Json j;
  j["count"] = s.count;
  if (s.count == 0) {
    j["mean_error_pct"] = nullptr;
    return j;
  }
  j["mean_error_pct"] = s.mean_pct;
  j["sd_error_pct"] = s.sd_sample_pct;
  j["sd_kind"] = "sample (n - 1)";
  j["sd_population_pct"] = s.sd_population_pct;
  j["max_error_pct"] = s.max_pct;
  j["max_error_pair"] = s.max_pair;
  j["mean_signed_error_pct"] = s.mean_signed_pct;
  j["within_1pct"] = s.within_1pct;
  j["within_2pct"] = s.within_2pct;
  j["within_3pct"] = s.within_3pct;
  j["within_3pct_all"] = s.within_3pct == s.count;
  return j;
}

Json optional_number(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

Json pair_json(const PairMeasurement& m, const std::vector<PairError>& errors,
               const std::vector<PairError>& printed) {
  Json j;
  j["pair"] = m.pair;
  j["scene"] = m.scene;
  j["line"] = m.line;
  j["a"] = m.a.text();
  j["b"] = m.b.text();
  j["virtual_m"] = m.virtual_m;
  j["fabricated_m"] = optional_number(m.fabricated_m);
  j["printed_m"] = optional_number(m.printed_m);
  j["uncertainty_m"] = optional_number(m.uncertainty_m);
  for (const PairError& e : errors) {
    if (e.pair != m.pair) continue;
    j["error_m"] = e.error_m;
    j["error_pct"] = e.error_pct;
    j["abs_error_pct"] = e.abs_error_pct;
    j["error_bar_pct"] = e.uncertainty_pct;
    j["error_bar_from"] = e.uncertainty_from_rounding ? "rounding of the values as written" : "uncertainty";
  }
  for (const PairError& e : printed)
    if (e.pair == m.pair) j["printed_error_pct"] = e.error_pct;
  j["provenance"] = to_string(m.provenance);
  j["measured_by"] = m.measured_by;
  j["date"] = m.date;
  j["source"] = m.source;
  if (!m.note.empty()) j["note"] = m.note;
  return j;
}

Json prediction_json(const Prediction& p) {
  Json j;
  j["scene"] = p.scene_name;
  j["scene_file"] = p.scene_file;
  j["scale"] = p.scale;
  j["paper"] = p.paper;
  const ToleranceOptions& t = p.tolerances;
  j["model"] = {{"samples", t.samples},           {"seed", t.seed},
                {"cut_sd_mm", t.cut_sd_mm},       {"fold_angle_sd_deg", t.fold_angle_sd_deg},
                {"thickness_mm", *t.thickness_mm}, {"thickness_source", p.thickness_source},
                {"tab_offset_sd_mm", t.tab_offset_sd_mm}, {"fold_thickness", t.fold_thickness},
                {"tab_thickness", t.tab_thickness}, {"sag", p.sag},
                {"pieces", p.pieces},             {"folds", p.folds},
                {"tab_joints", p.tab_joints}};
  if (p.sag) j["sag_analysis"] = p.sag_analysis;
  j["band"] = "95 % (2.5th to 97.5th percentile of the samples)";
  j["outside_band"] = p.outside_band;
  Json pairs = Json::array();
  for (const PairPrediction& q : p.pairs) {
    Json e;
    e["pair"] = q.pair;
    e["a_m"] = {q.a_m.x(), q.a_m.y(), q.a_m.z()};
    e["b_m"] = {q.b_m.x(), q.b_m.y(), q.b_m.z()};
    e["nominal_m"] = q.nominal_m;
    e["file_virtual_m"] = q.csv_virtual_m;
    e["sag_m"] = q.sag_m;
    e["median_pct"] = q.median_pct;
    e["low_pct"] = q.low_pct;
    e["high_pct"] = q.high_pct;
    e["mean_pct"] = q.mean_pct;
    e["sd_pct"] = q.sd_pct;
    e["measured_pct"] = optional_number(q.measured_pct);
    e["outside_band"] = q.outside_band;
    Json shares;
    double total = 0.0;
    for (const auto& [name, mse] : q.source_mse_pct2) total += mse;
    for (const auto& [name, mse] : q.source_mse_pct2) shares[name] = total > 0.0 ? mse / total : 0.0;
    e["source_share"] = shares;
    e["dominant_source"] = q.dominant_source;
    pairs.push_back(e);
  }
  j["pairs"] = pairs;
  j["warnings"] = p.warnings;
  return j;
}

}  // namespace

Json accuracy_json(const AccuracyReport& r) {
  Json j;
  j["format"] = "papercraft.accuracy";
  j["format_version"] = 1;
  j["file"] = r.file;
  j["provenance"] = r.provenance;
  Json pairs = Json::array();
  for (const PairMeasurement& m : r.rows) pairs.push_back(pair_json(m, r.errors, r.printed_errors));
  j["pairs"] = pairs;
  j["error"] = "percent error = |fabricated - virtual| / virtual (PaperCraft3D section 7.2, Table 3)";
  const Json s = stats_json(r.stats);
  for (auto it = s.begin(); it != s.end(); ++it) j[it.key()] = it.value();
  if (r.printed_stats.count > 0) j["printed"] = stats_json(r.printed_stats);
  if (r.prediction) j["prediction"] = prediction_json(*r.prediction);
  return j;
}

std::string base64(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) | static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

}  // namespace papercraft::accuracy
