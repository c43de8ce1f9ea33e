#include "calibrate_command.hpp"

#include "command_entry.hpp"

#include <cstdio>
#include <filesystem>
#include <optional>

#include "papercraft/common/format.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/experiments/calibration_report.hpp"
#include "papercraft/sim/calibration.hpp"
#include "papercraft/sim/measurements.hpp"
#include "papercraft/sim/paper_type.hpp"

namespace papercraft::cli {
namespace {

}  // namespace

void CalibrateOptions::validate() const {
  if (csv.empty()) throw InputError("calibrate", "no measurements file given");
  if (model != "linear" && model != "elastica")
    throw InputError("--model", "must be 'linear' or 'elastica', got '" + model + "'");
  if (loss != "huber" && loss != "cauchy")
    throw InputError("--loss", "must be 'huber' or 'cauchy', got '" + loss + "'");
  if (!(loss_scale >= 0.0))
    throw InputError("--loss-scale", "must be positive, got " + format_double(loss_scale));
  if (loss_scale > 0.0 && !robust)
    throw InputError("--loss-scale", "needs --robust");
  if (no_png && no_svg) throw InputError("--no-png/--no-svg", "at least one plot format is needed");
}

int run_calibrate(const CalibrateOptions& options) {
  options.validate();
  sim::CalibrationOptions fit;
  fit.model = options.model == "linear" ? sim::BendingModel::Linear : sim::BendingModel::Elastica;
  if (options.robust)
    fit.loss = options.loss == "cauchy" ? sim::RobustLoss::Cauchy : sim::RobustLoss::Huber;
  fit.loss_scale = options.loss_scale;
  fit.fit_clamp_angle_offset = options.fit_clamp_offset;

  const sim::MeasurementSet data = sim::read_cantilever_csv(options.csv);
  std::optional<sim::PaperType> reference;
  if (!options.paper_type.empty()) {
    reference = options.papers_dir.empty()
                    ? sim::resolve_paper_type(options.paper_type)
                    : sim::resolve_paper_type(options.paper_type, {options.papers_dir});
  }
  const sim::CalibrationResult result = sim::calibrate(data, fit);

  experiments::CalibrationReportOptions report;
  report.output_dir =
      options.output_dir.empty()
          ? std::filesystem::path("calibration-" + std::filesystem::path(options.csv).stem().string())
          : std::filesystem::path(options.output_dir);
  report.paper_type_name = options.name;
  report.write_png = !options.no_png;
  report.write_svg = !options.no_svg;
  const experiments::CalibrationReportOutcome outcome = experiments::write_calibration_report(
      data, result, report, reference ? &*reference : nullptr);

  for (const auto& w : result.warnings) std::fprintf(stderr, "papercraft: warning: %s\n", w.c_str());
  if (!options.quiet) {
    std::printf("%s: %zu rows, %zu series, %s model%s\n", result.file.c_str(), data.rows.size(),
                result.series.size(), sim::to_string(fit.model),
                fit.loss == sim::RobustLoss::None
                    ? ""
                    : (std::string(", ") + sim::to_string(fit.loss) + " loss").c_str());
    for (const auto& s : result.series) {
      const sim::SeriesFit& f = s.fit(fit.model);
      const sim::SeriesFit& other =
          s.fit(fit.model == sim::BendingModel::Linear ? sim::BendingModel::Elastica
                                                        : sim::BendingModel::Linear);
      std::printf("  %s %s: ", s.paper_id.c_str(), sim::to_string(s.direction));
      if (f.status == sim::FitStatus::NoConvergence) {
        std::printf("FIT FAILED (%s)\n", f.reason.c_str());
        continue;
      }
      std::printf("E = %s +/- %s GPa (fit alone +/- %s), S_b = %s mN m, c = %s mm, "
                  "chi2/dof = %s, %d observations, strips %s-%s mm",
                  format_fixed(f.young_modulus_pa * 1e-9, 3).c_str(),
                  format_fixed(f.young_modulus_se_pa * 1e-9, 3).c_str(),
                  format_fixed(f.young_modulus_se_fit_pa * 1e-9, 3).c_str(),
                  format_fixed(f.bending_stiffness_n_m * 1e3, 4).c_str(),
                  format_fixed(f.bending_length_m * 1e3, 2).c_str(),
                  format_fixed(f.reduced_chi_square, 2).c_str(), f.observations,
                  format_fixed(s.min_length_m * 1e3, 0).c_str(), format_fixed(s.max_length_m * 1e3, 0).c_str());
      if (other.status != sim::FitStatus::NoConvergence)
        std::printf("; %s model: E = %s GPa", sim::to_string(other.model),
                    format_fixed(other.young_modulus_pa * 1e-9, 3).c_str());
      if (f.status == sim::FitStatus::CovarianceFailed) std::printf(" (NO STANDARD ERROR)");
      std::printf("\n");
    }
    std::printf("wrote %s:", report.output_dir.string().c_str());
    for (const auto& f : outcome.files) std::printf(" %s", f.c_str());
    std::printf("\n");
  }
  if (!outcome.paper_ids_failed.empty() || !result.all_converged(fit.model)) {
    std::fprintf(stderr,
                 "papercraft: error: the %s fit did not succeed for every series; see "
                 "calibration-summary.json (no paper type written for:",
                 sim::to_string(fit.model));
    for (const auto& id : outcome.paper_ids_failed) std::fprintf(stderr, " %s", id.c_str());
    std::fprintf(stderr, ")\n");
    return 1;
  }
  return 0;
}

}  // namespace papercraft::cli

PAPERCRAFT_COMMAND_ENTRY(calibrate, papercraft::cli::CalibrateOptions, papercraft::cli::run_calibrate)
