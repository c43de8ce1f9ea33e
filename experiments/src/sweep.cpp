// Sweeps of the support search (experiments/include/papercraft/experiments/sweep.hpp).
#include "papercraft/experiments/sweep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <sstream>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"

namespace papercraft::experiments {
namespace {

using fab::ModelSupports;
using fab::SupportOptions;
using fab::SupportResult;

double parse_number(const std::string& text, const std::string& where) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || !std::isfinite(v)) {
    throw InputError(where, "'" + text + "' is not a number");
  }
  return v;
}

std::vector<double> parse_range(const std::string& range, const std::string& where) {
  const std::size_t a = range.find(':'), b = range.find(':', a + 1);
  const double start = parse_number(range.substr(0, a), where);
  const double stop = parse_number(range.substr(a + 1, b - a - 1), where);
  const double step = parse_number(range.substr(b + 1), where);
  if (!(step > 0.0)) throw InputError(where, "the step must be positive");
  if (stop < start) throw InputError(where, "STOP is below START");
  const double count = std::floor((stop - start) / step + 1e-9) + 1.0;
  if (count > 10000) throw InputError(where, "gives more than 10000 values");
  std::vector<double> values;
  for (int k = 0; k < static_cast<int>(count); ++k) {
    // Rounded to 12 digits so 0:1:0.1 gives 0.3, not 0.30000000000000004.
    const double v = start + k * step;
    values.push_back(std::round(v * 1e12) / 1e12);
  }
  return values;
}

// One setting: `base` with row's values of every parameter.
SupportOptions setting_of(const SupportOptions& base, const std::vector<SweepParameter>& params,
                          const std::vector<double>& values) {
  const auto swept = [&](const char* name) {
    return std::any_of(params.begin(), params.end(), [&](const SweepParameter& p) { return p.name == name; });
  };
  SupportOptions o = base;
  for (std::size_t k = 0; k < params.size(); ++k) {
    const double x = values[k];
    const std::string& n = params[k].name;
    if (n == "kI") o.k_visibility = x;
    if (n == "kD") o.k_deformation = x;
    if (n == "S_min") o.s_min_m = x;
    if (n == "min_margin") o.min_margin_m = x;
    if (n == "d_m") o.d_m_m = x;
    if (n == "spacing") o.candidate_spacing_m = x;
    if (n == "resolution" || n == "max_supports") {
      if (x != std::round(x)) throw InputError("--param " + n, "needs whole numbers, not " + format_double(x));
      (n == "resolution" ? o.resolution_px : o.max_supports_per_model) = static_cast<int>(x);
    }
  }
  if (swept("kD") && !swept("kI")) o.k_visibility = 1.0 - o.k_deformation;
  if (swept("kI") && !swept("kD")) o.k_deformation = 1.0 - o.k_visibility;
  try {
    o.validate();
  } catch (const InputError& e) {
    std::string setting;
    for (std::size_t k = 0; k < params.size(); ++k) {
      setting += (k ? ", " : "") + params[k].name + "=" + format_double(values[k]);
    }
    throw e.within("sweep setting " + setting);
  }
  return o;
}

// Settings that differ only in what solve() may change share a pool: the key leaves those out.
std::string pool_key(SupportOptions o) {
  o.k_visibility = o.k_deformation = o.s_min_m = o.min_margin_m = 0.0;
  o.max_supports_per_model = 0;
  o.base = SupportOptions::Base::SupportPolygon;
  return fab::support_options_json(o).dump();
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

const std::vector<std::string>& sweep_parameter_names() {
  static const std::vector<std::string> names{"kI",  "kD",      "S_min",      "min_margin",
                                              "d_m", "spacing", "resolution", "max_supports"};
  return names;
}

SweepParameter parse_sweep_parameter(const std::string& spec) {
  const std::string where = "--param '" + spec + "'";
  const std::size_t eq = spec.find('=');
  if (eq == std::string::npos) throw InputError(where, "must be NAME=START:STOP:STEP or NAME=V1,V2,...");
  SweepParameter p;
  p.name = spec.substr(0, eq);
  const auto& names = sweep_parameter_names();
  if (std::find(names.begin(), names.end(), p.name) == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw InputError(where, "'" + p.name + "' is not a sweepable setting (known: " + known + ")");
  }
  const std::string range = spec.substr(eq + 1);
  if (std::count(range.begin(), range.end(), ':') == 2) {
    p.values = parse_range(range, where);
  } else {
    std::stringstream list(range);
    std::string item;
    while (std::getline(list, item, ',')) p.values.push_back(parse_number(item, where));
  }
  if (p.values.empty()) throw InputError(where, "gives no values");
  return p;
}

SweepSettings expand_sweep(const SupportOptions& base, std::vector<SweepParameter> parameters) {
  for (std::size_t a = 0; a < parameters.size(); ++a) {
    for (std::size_t b = 0; b < a; ++b) {
      if (parameters[b].name == parameters[a].name) {
        throw InputError("--param " + parameters[a].name, "is given twice");
      }
    }
  }
  SweepSettings s;
  s.parameters = std::move(parameters);
  std::size_t rows = 1;
  for (const SweepParameter& p : s.parameters) rows *= p.values.size();
  if (rows > 100000) throw InputError("sweep", "has " + std::to_string(rows) + " settings (more than 100000)");
  for (std::size_t row = 0; row < rows; ++row) {
    std::vector<std::size_t> index(s.parameters.size());
    std::size_t rest = row;
    for (std::size_t k = s.parameters.size(); k-- > 0;) {
      index[k] = rest % s.parameters[k].values.size();
      rest /= s.parameters[k].values.size();
    }
    std::vector<double> v;
    for (std::size_t k = 0; k < s.parameters.size(); ++k) v.push_back(s.parameters[k].values[index[k]]);
    s.options.push_back(setting_of(base, s.parameters, v));
    s.values.push_back(std::move(v));
  }
  return s;
}

namespace {

SweepPhysicsRow physics_row(const check::PhysicsPlacement& p) {
  SweepPhysicsRow row;
  row.supports = p.placed.support_count();
  row.supports_added = p.added();
  row.samples_over_d_m = p.check.samples_over_d_m;
  row.verifications = static_cast<int>(p.rounds.size());
  for (const check::PhysicsModel& m : p.models) {
    row.verified_models += m.verdict == check::Verdict::Verified;
    if (!m.stop.empty()) row.reasons += (row.reasons.empty() ? "" : " | ") + m.name + ": " + m.stop;
  }
  return row;
}

}  // namespace

SweepResult run_sweep(const fab::LoadedScene& loaded, const SweepSettings& settings,
                      const check::PhysicsOptions* physics) {
  SweepResult sweep;
  sweep.settings = settings;
  const std::size_t rows = settings.options.size();
  // Rows grouped by pool, in order of first appearance.
  std::vector<std::string> keys;
  std::map<std::string, std::vector<std::size_t>> rows_of;
  for (std::size_t row = 0; row < rows; ++row) {
    const std::string key = pool_key(settings.options[row]);
    if (!rows_of.count(key)) keys.push_back(key);
    rows_of[key].push_back(row);
  }
  sweep.results.resize(rows);
  sweep.row_seconds.assign(rows, 0.0);
  sweep.reused_problem.assign(rows, 1);
  const auto start = std::chrono::steady_clock::now();
  for (const std::string& key : keys) {
    const std::vector<std::size_t>& rows_here = rows_of[key];
    const auto build_start = std::chrono::steady_clock::now();
    const std::unique_ptr<fab::SupportProblem> owned =
        fab::make_support_problem(loaded, settings.options[rows_here.front()]);
    const fab::SupportProblem& problem = *owned;
    const double build_seconds = seconds_since(build_start);
    std::vector<SupportOptions> group;
    for (std::size_t row : rows_here) group.push_back(settings.options[row]);
    std::vector<SupportResult> solved = problem.solve_all(group);
    for (std::size_t k = 0; k < rows_here.size(); ++k) {
      const std::size_t row = rows_here[k];
      // A row's time: its search, plus building the pool for the row that built it.
      sweep.row_seconds[row] = solved[k].seconds_total - solved[k].seconds_setup + (k == 0 ? build_seconds : 0.0);
      sweep.reused_problem[row] = k != 0;
      sweep.results[row] = std::move(solved[k]);
    }
  }
  sweep.pools_built = keys.size();
  if (physics) {
    for (const SupportOptions& o : settings.options) {
      sweep.physics.push_back(physics_row(check::place_verified_supports(loaded, o, *physics)));
    }
  }
  sweep.seconds = seconds_since(start);
  return sweep;
}

std::string sweep_csv(const fab::LoadedScene& loaded, const SweepResult& sweep, bool times) {
  std::ostringstream csv;
  for (const SweepParameter& p : sweep.settings.parameters) csv << p.name << ',';
  csv << "k_visibility,k_deformation,s_min_m,d_m_m,candidate_spacing_m,resolution_px,candidates,supports,models,"
         "stable_models,visibility_mean,deformation_mean,stability_max_m,margin_min_m,reused_problem,search_passes,"
         "seconds,status,reasons";
  const bool physics = !sweep.physics.empty();
  if (physics) {
    csv << ",physics_supports,supports_added,verified_models,shell_samples_over_d_m,verifications,physics_reasons";
  }
  csv << '\n';
  for (std::size_t row = 0; row < sweep.results.size(); ++row) {
    const SupportOptions& o = sweep.settings.options[row];
    const SupportResult& r = sweep.results[row];
    std::size_t supports = 0, stable = 0;
    double i_sum = 0.0, d_sum = 0.0, s_max = 0.0, margin_min = INFINITY;
    std::string reasons;
    for (std::size_t m = 0; m < r.models.size(); ++m) {
      const ModelSupports& s = r.models[m];
      supports += s.chosen.size();
      stable += s.status == ModelSupports::Status::Stable;
      i_sum += s.visibility;
      d_sum += s.deformation;
      s_max = std::max(s_max, s.stability_m);
      margin_min = std::min(margin_min, s.margin_m);
      if (!s.reason.empty()) reasons += (reasons.empty() ? "" : " | ") + loaded.fab.models[m].name + ": " + s.reason;
    }
    const double n = static_cast<double>(std::max<std::size_t>(r.models.size(), 1));
    for (double v : sweep.settings.values[row]) csv << format_double(v) << ',';
    csv << format_double(o.k_visibility) << ',' << format_double(o.k_deformation) << ',' << format_double(o.s_min_m)
        << ',' << format_double(o.d_m_m) << ',' << format_double(o.candidate_spacing_m) << ',' << o.resolution_px
        << ',' << r.candidates.size() << ',' << supports << ',' << r.models.size() << ',' << stable << ','
        << format_double(i_sum / n) << ',' << format_double(d_sum / n) << ',' << format_double(s_max) << ','
        << format_double(margin_min) << ',' << (sweep.reused_problem[row] ? "yes" : "no") << ',' << r.passes << ','
        << format_double(times ? sweep.row_seconds[row] : 0.0) << ',' << (r.all_stable() ? "stable" : "incomplete")
        << ',' << fab::csv_field(reasons);
    if (physics) {
      const SweepPhysicsRow& p = sweep.physics[row];
      csv << ',' << p.supports << ',' << p.supports_added << ',' << p.verified_models << ',' << p.samples_over_d_m
          << ',' << p.verifications << ',' << fab::csv_field(p.reasons);
    }
    csv << '\n';
  }
  return csv.str();
}

}  // namespace papercraft::experiments
