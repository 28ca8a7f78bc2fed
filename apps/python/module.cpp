// mixlab._mixlab: the compiled part of the Python module (docs/python.md). Each function takes a
// command's options as the CLI's own argument list, which the Python face (mixlab/__init__.py)
// builds from keyword arguments; CLI11 fills the command's options struct with the CLI's own
// option definitions (apps/documents.h), and the document comes from the same code as `--json`.
// Errors: bad input (std::invalid_argument, a CLI11 parse error) -> ValueError, anything else ->
// RuntimeError, with the message the CLI prints after "mixlab: error:" / "mixlab: failed:".
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <exception>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "appkit/presets.h"
#include "appkit/run_info.h"
#include "documents.h"
#include "mixlab/dem/lab/protocol.h"

namespace py = pybind11;
using nlohmann::json;

namespace mixlab::apps {
namespace {

py::object to_python(const json& j) {
  switch (j.type()) {
    case json::value_t::null:
      return py::none();
    case json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case json::value_t::number_float:
      return py::float_(j.get<double>());
    case json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case json::value_t::array: {
      py::list out;
      for (const auto& v : j) out.append(to_python(v));
      return out;
    }
    case json::value_t::object: {
      py::dict out;
      for (auto it = j.begin(); it != j.end(); ++it) out[py::str(it.key())] = to_python(it.value());
      return out;
    }
    default:
      return py::none();
  }
}

// An error caught where the GIL may be released, raised once it is held again.
struct Failure {
  bool bad_input = false;
  std::string message;
};

// Runs `work` (without the GIL when `release`), mapping the CLI's exceptions as main() does.
json guarded(const std::function<json()>& work, bool release) {
  Failure failure;
  bool failed = false;
  json result;
  {
    std::optional<py::gil_scoped_release> unlocked;
    if (release) unlocked.emplace();
    try {
      result = work();
    } catch (const CLI::ParseError& e) {
      failed = true, failure = {true, e.what()};
    } catch (const std::invalid_argument& e) {
      failed = true, failure = {true, e.what()};
    } catch (const std::exception& e) {
      failed = true, failure = {false, e.what()};
    }
  }
  if (failed) {
    if (failure.bad_input) throw py::value_error(failure.message);
    PyErr_SetString(PyExc_RuntimeError, failure.message.c_str());
    throw py::error_already_set();
  }
  return result;
}

// Fills a command's options from an argument list through its CLI11 definitions.
template <class Options, class Add>
void parse_into(const std::string& name, Options& options, Add add, std::vector<std::string> args) {
  CLI::App app{"mixlab " + name, name};
  add(app, options);
  std::reverse(args.begin(), args.end());  // CLI11 takes the vector last argument first
  app.parse(args);
}

py::object fit(const std::vector<double>& values, const std::vector<std::string>& args) {
  return to_python(guarded(
      [&] {
        FitCommandOptions o;
        parse_into("fit", o, add_fit_options, args);
        return fit_document(values, o, "values");
      },
      false));
}

py::object forcefit(const std::vector<double>& forces, const std::vector<std::string>& stages,
                    const std::vector<std::string>& args) {
  return to_python(guarded(
      [&] {
        ForcefitOptions o;
        parse_into("forcefit", o, add_forcefit_options, args);
        return forcefit_document(forces, stages, o, "forces");
      },
      false));
}

py::object crush(const std::vector<std::string>& args) {
  return to_python(guarded(
      [&] {
        CrushOptions o;
        parse_into("crush", o, add_crush_options, args);
        return crush_document(o);
      },
      false));
}

py::object lab(const std::string& test, const std::vector<std::string>& args) {
  return to_python(guarded(
      [&] {
        const dem::lab::LabTest t = dem::lab::parse_lab_test(test);
        LabArgs a;
        parse_into("lab " + test, a, add_lab_options, args);
        a.print_result = false;
        return run_lab(t, a);
      },
      true));
}

py::object specimen(const std::vector<std::string>& args) {
  return to_python(guarded(
      [&] {
        SpecimenArgs a;
        parse_into("specimen", a, add_specimen_options, args);
        a.print_result = false;
        return run_specimen(a);
      },
      true));
}

py::object presets() {
  return to_python(guarded([] { return presets_json(list_presets()); }, false));
}

std::string resolve(const std::string& name, double pixel_mm) {
  return guarded([&] { return json(resolve_materials(name, pixel_mm).string()); }, false)
      .get<std::string>();
}

std::string data_folder() {
  return guarded([] { return json(data_dir().string()); }, false).get<std::string>();
}

}  // namespace
}  // namespace mixlab::apps

PYBIND11_MODULE(_mixlab, m) {
  namespace a = mixlab::apps;
  m.doc() = "mixlab's compiled commands; use the functions of the mixlab package (docs/python.md).";
  m.attr("__version__") = MIXLAB_VERSION;
  m.def("fit", &a::fit, py::arg("values"), py::arg("args"),
        "`mixlab fit --json` on values in memory; args are the command's options.");
  m.def("forcefit", &a::forcefit, py::arg("forces"), py::arg("stages"), py::arg("args"),
        "`mixlab forcefit --json` on forces in memory (stages: one label a force, or empty).");
  m.def("crush", &a::crush, py::arg("args"),
        "`mixlab crush --json`; args are the command's options.");
  m.def("lab", &a::lab, py::arg("test"), py::arg("args"),
        "`mixlab lab TEST --json` (writes its --out folder); the GIL is released while it runs.");
  m.def("specimen", &a::specimen, py::arg("args"),
        "`mixlab specimen --json` (writes its --out folder); the GIL is released while it runs.");
  m.def("presets", &a::presets, "`mixlab presets --json`.");
  m.def("resolve_materials", &a::resolve, py::arg("name_or_path"), py::arg("pixel_mm"),
        "The file a --materials value names at this pixel size.");
  m.def("data_dir", &a::data_folder, "The shipped data folder this module uses.");
}
