// Calibration from Python (sim/calibration.hpp, §5.3: "we can experimentally determine Young's
// modulus by observing beam deflections at different lengths"): cantilever measurement files
// read, every series fitted with the linear model (Eq. 4) and the heavy elastica, the fits'
// residuals as NumPy arrays, the calibrated paper type, and the models' predictions for plots.

#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/sim/calibration.hpp"
#include "papercraft/sim/measurements.hpp"
#include "papercraft/sim/paper_type.hpp"

namespace papercraft::python {

namespace {

using sim::BendingModel;
using sim::TipObservable;

BendingModel parse_model(const std::string& text) {
  if (text == "linear") return BendingModel::Linear;
  if (text == "elastica") return BendingModel::Elastica;
  throw InputError("model '" + text + "'", "must be 'linear' or 'elastica'");
}

sim::RobustLoss parse_loss(const std::string& text) {
  if (text == "none") return sim::RobustLoss::None;
  if (text == "huber") return sim::RobustLoss::Huber;
  if (text == "cauchy") return sim::RobustLoss::Cauchy;
  throw InputError("loss '" + text + "'", "must be 'none', 'huber' or 'cauchy'");
}

TipObservable parse_observable(const std::string& text) {
  for (const TipObservable o : {TipObservable::VerticalDeflection, TipObservable::TipAngle, TipObservable::ChordAngle}) {
    if (text == sim::to_string(o)) return o;
  }
  throw InputError("observable '" + text + "'", "must be 'tip_deflection', 'tip_angle' or 'chord_angle'");
}

double or_nan(const std::optional<double>& v) { return v.value_or(std::numeric_limits<double>::quiet_NaN()); }

// One array per column (SI units: metres, radians, kg/m²; NaN where a row has no such value).
py::dict measurement_rows(const sim::MeasurementSet& set) {
  std::vector<int> line;
  std::vector<double> length, width, deflection, tip_angle, chord_angle, clamp, thickness, grammage;
  py::list paper_id, direction, provenance;
  for (const sim::CantileverMeasurement& r : set.rows) {
    line.push_back(r.line);
    length.push_back(r.strip_length_m);
    width.push_back(r.strip_width_m);
    deflection.push_back(or_nan(r.tip_deflection_m));
    tip_angle.push_back(or_nan(r.tip_angle_rad));
    chord_angle.push_back(or_nan(r.chord_angle_rad));
    clamp.push_back(r.clamp_angle_rad);
    thickness.push_back(r.thickness_m);
    grammage.push_back(r.grammage_kg_m2);
    paper_id.append(r.paper_id);
    direction.append(sim::to_string(r.direction));
    provenance.append(sim::to_string(r.provenance));
  }
  py::dict d;
  d["line"] = ints(line);
  d["paper_id"] = paper_id;
  d["direction"] = direction;
  d["provenance"] = provenance;
  d["strip_length_m"] = doubles(length);
  d["strip_width_m"] = doubles(width);
  d["tip_deflection_m"] = doubles(deflection);
  d["tip_angle_rad"] = doubles(tip_angle);
  d["chord_angle_rad"] = doubles(chord_angle);
  d["clamp_angle_rad"] = doubles(clamp);
  d["thickness_m"] = doubles(thickness);
  d["grammage_kg_m2"] = doubles(grammage);
  return d;
}

py::dict fit_dict(const sim::SeriesFit& f) {
  std::vector<int> line;
  std::vector<double> length, measured, predicted, uncertainty, residual, kappa;
  py::list observable;
  for (const sim::ObservationResidual& r : f.residuals) {
    line.push_back(r.line);
    length.push_back(r.strip_length_m);
    measured.push_back(r.measured);
    predicted.push_back(r.predicted);
    uncertainty.push_back(r.uncertainty);
    residual.push_back(r.normalized_residual);
    kappa.push_back(r.kappa);
    observable.append(sim::to_string(r.observable));
  }
  py::dict d;
  d["model"] = sim::to_string(f.model);
  d["status"] = sim::to_string(f.status);
  d["reason"] = f.reason;
  d["observations"] = f.observations;
  d["bending_stiffness_n_m"] = f.bending_stiffness_n_m;
  d["bending_length_m"] = f.bending_length_m;
  d["clamp_angle_offset_rad"] = f.clamp_angle_offset_rad;
  d["young_modulus_pa"] = f.young_modulus_pa;
  d["young_modulus_se_pa"] = f.young_modulus_se_pa;
  d["young_modulus_se_fit_pa"] = f.young_modulus_se_fit_pa;
  d["reduced_chi_square"] = f.reduced_chi_square;
  d["max_kappa"] = f.max_kappa;
  py::dict residuals;
  residuals["line"] = ints(line);
  residuals["observable"] = observable;
  residuals["strip_length_m"] = doubles(length);
  residuals["measured"] = doubles(measured);
  residuals["predicted"] = doubles(predicted);
  residuals["uncertainty"] = doubles(uncertainty);
  residuals["normalized_residual"] = doubles(residual);
  residuals["kappa"] = doubles(kappa);
  d["residuals"] = residuals;
  return d;
}

py::dict series_dict(const sim::SeriesCalibration& s) {
  py::dict d;
  d["paper_id"] = s.paper_id;
  d["direction"] = sim::to_string(s.direction);
  d["rows"] = s.rows.size();
  d["thickness_m"] = s.thickness_m;
  d["grammage_kg_m2"] = s.grammage_kg_m2;
  d["min_length_m"] = s.min_length_m;
  d["max_length_m"] = s.max_length_m;
  d["synthetic_rows"] = s.synthetic_rows;
  d["linear"] = fit_dict(s.linear);
  d["elastica"] = fit_dict(s.elastica);
  d["linear_limit_length_m"] = s.linear_limit_length_m;
  d["max_linear_overestimate"] = s.max_linear_overestimate;
  d["warnings"] = s.warnings;
  return d;
}

struct CalibrationHandle {
  std::shared_ptr<sim::MeasurementSet> data;
  sim::CalibrationResult result;
};

std::shared_ptr<sim::MeasurementSet> read_measurements(const std::filesystem::path& path) {
  py::gil_scoped_release release;
  return std::make_shared<sim::MeasurementSet>(sim::read_cantilever_csv(path));
}

std::shared_ptr<CalibrationHandle> calibrate(const py::object& data, const std::string& model, const std::string& loss,
                                             double loss_scale, bool fit_clamp_angle_offset) {
  auto h = std::make_shared<CalibrationHandle>();
  if (py::isinstance<sim::MeasurementSet>(data)) {
    h->data = data.cast<std::shared_ptr<sim::MeasurementSet>>();
  } else {
    h->data = read_measurements(data.cast<std::filesystem::path>());
  }
  sim::CalibrationOptions options;
  options.model = parse_model(model);
  options.loss = parse_loss(loss);
  options.loss_scale = loss_scale;
  options.fit_clamp_angle_offset = fit_clamp_angle_offset;
  options.validate();
  py::gil_scoped_release release;
  h->result = sim::calibrate(*h->data, options);
  return h;
}

py::array_t<double> predict(const std::string& model, const std::string& observable,
                            const std::vector<double>& strip_length_m, double grammage_kg_m2, double clamp_angle_rad,
                            double bending_stiffness_n_m, double clamp_angle_offset_rad) {
  const BendingModel m = parse_model(model);
  const TipObservable o = parse_observable(observable);
  std::vector<double> out;
  for (const double length : strip_length_m) {
    out.push_back(sim::predict_observable(m, o, length, grammage_kg_m2, clamp_angle_rad, bending_stiffness_n_m,
                                          clamp_angle_offset_rad));
  }
  return doubles(out);
}

}  // namespace

void bind_calibration(py::module_& m) {
  py::class_<sim::MeasurementSet, std::shared_ptr<sim::MeasurementSet>>(
      m, "Measurements", "A cantilever measurement file (data/measurements/README.md).")
      .def_readonly("file", &sim::MeasurementSet::file)
      .def_readonly("comments", &sim::MeasurementSet::comments)
      .def_property_readonly("row_count", [](const sim::MeasurementSet& s) { return s.rows.size(); })
      .def_property_readonly("rows", &measurement_rows);
  py::class_<CalibrationHandle, std::shared_ptr<CalibrationHandle>>(
      m, "Calibration", "Every series of a measurement file fitted with both models (sim::calibrate).")
      .def_property_readonly("measurements", [](const CalibrationHandle& h) { return h.data; })
      .def_property_readonly("series",
                             [](const CalibrationHandle& h) {
                               py::list out;
                               for (const auto& s : h.result.series) out.append(series_dict(s));
                               return out;
                             })
      .def_property_readonly("warnings", [](const CalibrationHandle& h) { return h.result.warnings; })
      .def_property_readonly("paper_ids", [](const CalibrationHandle& h) { return h.result.paper_ids(); })
      .def("summary", [](const CalibrationHandle& h) {
        return json_text_to_python(sim::calibration_summary_json(h.result, *h.data));
      }, "The calibration summary JSON as `papercraft calibrate` writes it, as a dict.")
      .def(
          "paper_type",
          [](const CalibrationHandle& h, const std::string& paper_id, const std::string& name) {
            return json_text_to_python(sim::paper_type_to_json(sim::calibrated_paper_type(h.result, paper_id, name)));
          },
          py::arg("paper_id"), py::arg("name"), "The calibrated paper type as a paper-type file's dict.");
  m.def("read_measurements", &read_measurements, py::arg("path"));
  m.def(
      "parse_measurements",
      [](const std::string& text, const std::string& file_label) {
        return std::make_shared<sim::MeasurementSet>(sim::parse_cantilever_csv(text, file_label));
      },
      py::arg("text"), py::arg("file_label") = "measurements");
  m.def("calibrate", &calibrate, py::arg("data"), py::kw_only(), py::arg("model") = "elastica",
        py::arg("loss") = "none", py::arg("loss_scale") = 0.0, py::arg("fit_clamp_angle_offset") = false,
        "Fits every series of a measurement file (a path or Measurements) with Eq. 4 and the heavy elastica.");
  m.def("predict", &predict, py::arg("model"), py::arg("observable"), py::arg("strip_length_m"), py::kw_only(),
        py::arg("grammage_kg_m2"), py::arg("clamp_angle_rad") = 0.0, py::arg("bending_stiffness_n_m"),
        py::arg("clamp_angle_offset_rad") = 0.0,
        "A model's prediction (m or rad) for strips of the given lengths (sim::predict_observable).");
}

}  // namespace papercraft::python
