#include "report_commands.hpp"

#include "command_entry.hpp"

#include <cmath>
#include <cstdio>

#include "papercraft/accuracy/accuracy.hpp"
#include "papercraft/accuracy/plot.hpp"
#include "papercraft/accuracy/prediction.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/common/format.hpp"
#include "papercraft/fab/print/fabrication.hpp"

namespace papercraft::cli {
namespace {

accuracy::ToleranceOptions tolerance_options(const ReportAccuracyOptions& o) {
  accuracy::ToleranceOptions t;
  t.samples = o.samples;
  t.seed = o.seed;
  t.cut_sd_mm = o.cut_sd_mm;
  t.fold_angle_sd_deg = o.fold_sd_deg;
  t.tab_offset_sd_mm = o.tab_sd_mm;
  t.thickness_mm = o.thickness_mm;
  t.fold_thickness = o.fold_thickness;
  t.tab_thickness = o.tab_thickness;
  t.validate();
  return t;
}

// --scale, else the file's scale column (one value for every row that gives it), else unset.
std::optional<double> prediction_scale(const ReportAccuracyOptions& o, const accuracy::MeasurementFile& file) {
  if (o.scale) {
    if (!(*o.scale > 0.0) || !std::isfinite(*o.scale))
      throw InputError("--scale " + format_double(*o.scale), "must be a positive number");
    return o.scale;
  }
  std::optional<double> scale;
  for (const accuracy::PairMeasurement& m : file.pairs) {
    if (!m.scale) continue;
    if (scale && *scale != *m.scale)
      throw InputError(m.where() + ": scale", "the rows give different scales (" + format_double(*scale) + " and " +
                                                  format_double(*m.scale) + "); pass --scale");
    scale = m.scale;
  }
  return scale;
}

accuracy::Prediction predict(const ReportAccuracyOptions& o, const accuracy::MeasurementFile& file) {
  accuracy::PredictOptions po;
  po.tolerances = tolerance_options(o);
  po.sag = o.sag;
  po.place = o.place;
  po.show_progress = o.show_progress;
  po.verify.shell.mesh_size_m = o.mesh_size_m;
  po.verify.shell.buckling = false;  // the sag needs the static solution only
  po.verify.nonlinear = check::NonlinearMode::Never;
  check_support_flags(o.flags);
  const fab::LoadedScene loaded = fab::load_for_fabrication(o.scene, o.flags, prediction_scale(o, file));
  fab::FabricationSettings settings;
  settings.sheet.paper = fab::parse_paper(o.paper);
  settings.sheet.margin_mm = o.margin_mm;
  settings.scale = loaded.scene.settings.physical_scale;
  po.printable = fab::guided_printable_area(settings);
  const fab::SupportOptions placement = fab::resolve_support_options(loaded.scene, o.flags);
  return accuracy::predict_errors(file, loaded, placement, po);
}

void print_summary(const accuracy::AccuracyReport& r, const std::filesystem::path& dir) {
  const accuracy::ErrorStats& s = r.stats;
  std::printf("accuracy of %zu pairs (%s) -> %s\n", r.rows.size(), r.provenance.c_str(), dir.string().c_str());
  if (s.count > 0) {
    std::printf("  fabricated: mean %s %% +- %s %% (sample SD, n - 1; population %s %%), largest %s %% (%s), "
                "within 1/2/3 %%: %d/%d/%d of %d\n",
                format_fixed(s.mean_pct, 2).c_str(), format_fixed(s.sd_sample_pct, 2).c_str(),
                format_fixed(s.sd_population_pct, 2).c_str(), format_fixed(s.max_pct, 2).c_str(), s.max_pair.c_str(),
                s.within_1pct, s.within_2pct, s.within_3pct, s.count);
  } else {
    std::printf("  no fabricated distances in the file\n");
  }
  if (r.prediction) {
    std::printf("  predicted on '%s' (%d samples, seed %llu): %d measured pairs outside the 95 %% band\n",
                r.prediction->scene_name.c_str(), r.prediction->tolerances.samples,
                static_cast<unsigned long long>(r.prediction->tolerances.seed), r.prediction->outside_band);
    for (const accuracy::PairPrediction& q : r.prediction->pairs)
      std::printf("    %s: median %s %%, band %s .. %s %%, dominant %s\n", q.pair.c_str(),
                  format_fixed(q.median_pct, 3).c_str(), format_fixed(q.low_pct, 3).c_str(),
                  format_fixed(q.high_pct, 3).c_str(), q.dominant_source.c_str());
    for (const std::string& w : r.prediction->warnings) std::printf("  warning: %s\n", w.c_str());
  }
}

}  // namespace

int run_report_accuracy(const ReportAccuracyOptions& options) {
  const accuracy::MeasurementFile file = accuracy::read_measurement_csv(options.csv);
  accuracy::AccuracyReport report = accuracy::make_report(file);
  if (!options.scene.empty()) accuracy::attach_prediction(report, predict(options, file));
  const std::string png = accuracy::accuracy_png(report);
  OutputSet out(options.output_dir);
  out.add_text("accuracy.json", accuracy::accuracy_json(report).dump(2) + "\n");
  out.add_text("accuracy.md", accuracy::accuracy_markdown(report));
  out.add_text("accuracy.html", accuracy::accuracy_html(report, png));
  out.add_text("accuracy.png", png);
  out.add_text("accuracy.svg", accuracy::accuracy_svg(report));
  out.commit();
  std::fputs(out.removed_message().c_str(), stdout);
  print_summary(report, options.output_dir);
  return 0;
}

}  // namespace papercraft::cli

PAPERCRAFT_COMMAND_ENTRY(report_accuracy, papercraft::cli::ReportAccuracyOptions, papercraft::cli::run_report_accuracy)
