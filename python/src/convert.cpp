#include <algorithm>
#include <string>

#include "bindings.hpp"

namespace papercraft::python {

py::object json_text_to_python(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

py::object to_python(const nlohmann::ordered_json& json) { return json_text_to_python(json.dump()); }

std::string to_json_text(const py::handle& value) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  return py::module_::import("json").attr("dumps")(value).cast<std::string>();
}

namespace {

template <int N, class Point>
py::array_t<double> points(const std::vector<Point>& values) {
  py::array_t<double> out({static_cast<py::ssize_t>(values.size()), static_cast<py::ssize_t>(N)});
  auto view = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < values.size(); ++i) {
    for (int k = 0; k < N; ++k) view(static_cast<py::ssize_t>(i), k) = values[i][k];
  }
  return out;
}

}  // namespace

py::array_t<double> points3(const std::vector<Eigen::Vector3d>& values) { return points<3>(values); }
py::array_t<double> points2(const std::vector<Eigen::Vector2d>& values) { return points<2>(values); }

py::array_t<double> doubles(const std::vector<double>& values) {
  py::array_t<double> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

py::array_t<int> ints(const std::vector<int>& values) {
  py::array_t<int> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

void apply_kwargs(const py::kwargs& kwargs, const KwargSetters& setters, const std::string& what) {
  for (const auto& [key, value] : kwargs) {
    const std::string name = key.cast<std::string>();
    const auto setter = setters.find(name);
    if (setter == setters.end()) {
      std::string known;
      for (const auto& [k, unused] : setters) known += (known.empty() ? "" : ", ") + k;
      throw py::type_error(what + ": unknown keyword argument '" + name + "' (known: " + known + ")");
    }
    setter->second(value);
  }
}

}  // namespace papercraft::python
