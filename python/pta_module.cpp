// `import pta`: the harness for test campaigns written in Python (pytest, Robot Framework, OpenHTF). Each function
// does what the command of the same name does, with its options as keywords of the same names, and leaves the same
// files; results come back as the files' own dicts (summary.json, diagnosis.json) and signals as numpy arrays whose
// names carry their SI units (t_s, z_m, p_rel_Pa, ...). docs/python.md.

#include "controller/file/controller_file.hpp"
#include "diagnose/recording.hpp"
#include "harness/compare/compare.hpp"
#include "harness/diagnosis/diagnosis_files.hpp"
#include "harness/io/csv.hpp"
#include "harness/io/interrupt.hpp"
#include "harness/io/output_folder.hpp"
#include "harness/run/run_report.hpp"
#include "harness/run/scenario_run.hpp"
#include "harness/scenario/scenario.hpp"
#include "harness/simulate/open_loop.hpp"
#include "model/file/plant_file.hpp"
#include "model/file/strict_yaml.hpp"
#include "pta_version.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace py = pybind11;
using namespace pta;

namespace {

using Path = std::filesystem::path; // any path-like argument: str, bytes or pathlib.Path

/// An input file's path as the library takes it; FileNotFoundError (errno ENOENT, the path) when nothing is there, as
/// open() raises it.
std::string input(const Path& path) {
  std::error_code ignored;
  if (!std::filesystem::exists(path, ignored)) {
    PyErr_SetObject(PyExc_FileNotFoundError, py::make_tuple(ENOENT, std::strerror(ENOENT), path.string()).ptr());
    throw py::error_already_set();
  }
  return path.string();
}

/// KeyboardInterrupt after a run that SIGINT or SIGTERM stopped in order: its folder holds what an interrupted run
/// leaves (summary.json with the verdict "interrupted").
[[noreturn]] void raise_interrupted(const std::string& out) {
  PyErr_SetString(PyExc_KeyboardInterrupt, ("interrupted; the run so far is in " + out).c_str());
  throw py::error_already_set();
}

py::object from_json(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

py::array_t<double> array(const std::vector<double>& values) {
  return py::array_t<double>(values.size(), values.data());
}

/// Every column of a CSV the harness wrote, by its header name.
py::dict columns(const std::string& path) {
  const harness::CsvTable table = harness::read_csv(path);
  py::dict out;
  for (const std::string& name : table.header) out[py::str(name)] = array(table.values(name));
  return out;
}

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// pta-emulator, pta-controller and pta-bus: PTA_BIN_DIR, or the programs installed beside this module
/// (PREFIX/lib/python3.X/dist-packages -> PREFIX/bin; the build tree has the same layout).
std::string programs_folder() {
  if (const char* bin = std::getenv("PTA_BIN_DIR"); bin != nullptr && *bin != '\0') return bin;
  const std::string module = py::module_::import("pta").attr("__file__").cast<std::string>();
  return (std::filesystem::path(module).parent_path() / "../../../bin").lexically_normal().string();
}

py::dict scenario_dict(const harness::Scenario& s) {
  py::list moves, checks;
  for (const harness::ScenarioMove& m : s.moves)
    moves.append(py::dict(py::arg("at_s") = m.at, py::arg("target_m") = m.target, py::arg("duration_s") = m.duration));
  for (const harness::Check& c : s.checks) {
    checks.append(py::dict(py::arg("kind") = c.kind, py::arg("move") = c.move,
                           py::arg("limit") = from_json(harness::limit_json(c).dump())));
  }
  return py::dict(py::arg("name") = s.name, py::arg("file") = s.file, py::arg("description") = s.description,
                  py::arg("plant") = s.plant_path, py::arg("controller") = s.controller_path,
                  py::arg("target") = harness::to_string(s.target), py::arg("clock") = harness::to_string(s.clock),
                  py::arg("duration_s") = s.duration, py::arg("initial_position_m") = s.initial_position,
                  py::arg("effects") = s.effects, py::arg("expect_failure") = s.expect_failure,
                  py::arg("expect_failure_cause") = s.expect_failure.empty() ? "" : harness::to_string(s.expect_cause),
                  py::arg("moves") = moves, py::arg("checks") = checks);
}

} // namespace

PYBIND11_MODULE(pta, m) {
  m.doc() = "PTA hardware-in-the-loop test harness: run scenarios, simulate plants, diagnose recordings";
  m.attr("__version__") = PTA_VERSION;
  // The harness's progress lines go to stderr as the command's do; warnings and errors only, unless asked.
  spdlog::set_level(spdlog::level::warn);
  m.def(
      "set_log_level",
      [](const std::string& level) {
        const spdlog::level::level_enum chosen = spdlog::level::from_str(level);
        // from_str takes any unknown name for "off": a slip would silence the harness.
        if (chosen == spdlog::level::off && level != "off")
          throw py::value_error("set_log_level: '" + level +
                                "' is not a level; the levels are trace, debug, info, warn, error, critical and off");
        spdlog::set_level(chosen);
      },
      py::arg("level"), "trace, debug, info, warn, error, critical or off");

  py::class_<model::Plant>(m, "Plant", "a plant file: valve, PTA maps and mass-spring-damper (SI units)")
      .def("rest_pressure", &model::Plant::rest_pressure, py::arg("position_m"),
           "Pa relative at which the mass rests at this position, or None outside the maps")
      .def("__repr__",
           [](const model::Plant& p) {
             const model::MapRange& r = p.map_range();
             return fmt::format("<pta.Plant mass {} kg, stiffness {} N/m, damping {} N s/m, maps z [{}, {}] m x "
                                "p_rel [{}, {}] Pa>",
                                p.load().mass, p.load().stiffness, p.load().damping, r.z_min, r.z_max, r.p_min,
                                r.p_max);
           })
      .def_property_readonly("map_range", [](const model::Plant& p) {
        const model::MapRange& r = p.map_range();
        return py::dict(py::arg("z_min_m") = r.z_min, py::arg("z_max_m") = r.z_max, py::arg("p_min_Pa") = r.p_min,
                        py::arg("p_max_Pa") = r.p_max);
      });
  m.def(
      "load_plant", [](const Path& path) { return file::load_plant(input(path)); }, py::arg("path"),
      "reads and checks a plant file (an error naming the field and the rule)");

  m.def(
      "load_controller",
      [](const Path& path) {
        const file::ControllerFile c = file::load_controller(input(path));
        const controller::ControllerSettings& s = c.settings;
        return py::dict(py::arg("model") = c.model_path, py::arg("control_period_s") = s.control_period,
                        py::arg("feasibility_threshold") = s.feasibility_threshold,
                        py::arg("pressure_gain_kg_per_s_Pa") = s.gains.pressure,
                        py::arg("integral_gain_Pa_per_m_s") = s.gains.integral);
      },
      py::arg("path"), "reads and checks a controller file");

  m.def(
      "load_scenario", [](const Path& path) { return scenario_dict(harness::load_scenario(input(path))); },
      py::arg("path"), "reads and checks a scenario file: its moves and checks as a dict");

  m.def(
      "simulate",
      [](const Path& plant, const Path& valve, double period, double duration, std::optional<double> initial_pressure,
         int substeps) {
        const std::vector<harness::OpenLoopSample> samples =
            harness::simulate_valve_file({input(plant), input(valve), period, duration, initial_pressure, substeps});
        py::dict simulated;
        for (const harness::OpenLoopColumn& column : harness::open_loop_columns) {
          std::vector<double> values;
          values.reserve(samples.size());
          for (const harness::OpenLoopSample& s : samples) values.push_back(column.value(s));
          simulated[column.name] = array(values);
        }
        return simulated;
      },
      py::arg("plant"), py::arg("valve"), py::kw_only(), py::arg("period") = 1e-3, py::arg("duration") = 0.0,
      py::arg("initial_pressure") = py::none(), py::arg("substeps") = 1,
      "open loop: the plant driven by a valve profile CSV, as `pta-harness simulate`");

  m.def(
      "run",
      [](const Path& scenario, const Path& out, bool inproc, const Path& controller_build, bool without_faults,
         const std::string& bus, bool rig, bool compress) {
        harness::RunRequest request;
        request.scenario = input(scenario);
        request.out = out.string();
        request.inproc = inproc;
        request.controller_build = controller_build.empty() ? "" : input(controller_build);
        request.without_faults = without_faults;
        request.bus = bus;
        request.rig = rig;
        request.progress = false;
        request.compress = compress;
        request.bin_dir = programs_folder();
        harness::RunOutcome outcome;
        {
          py::gil_scoped_release released;            // a run takes a while: other Python threads go on meanwhile
          const harness::InterruptsCaught interrupts; // Ctrl-C stops the run in order, as the command's
          outcome = harness::run_and_report(request);
        }
        if (outcome.result.interrupted_by != 0) raise_interrupted(outcome.out_dir);
        py::dict result = from_json(text_of(outcome.out_dir + "/summary.json"));
        result["out"] = outcome.out_dir;
        result["passed"] = outcome.result.passed();
        result["signals"] = columns(outcome.out_dir + "/" + outcome.result.signals_file);
        return result;
      },
      py::arg("scenario"), py::kw_only(), py::arg("out") = "", py::arg("inproc") = false,
      py::arg("controller_build") = "", py::arg("without_faults") = false, py::arg("bus") = "", py::arg("rig") = false,
      py::arg("compress") = false,
      "runs a scenario as `pta-harness run` and returns summary.json as a dict (verdict, checks with value, unit and "
      "limit) with 'passed', 'out' and 'signals' (signals.csv's columns as numpy arrays)");

  m.def(
      "diagnose",
      [](const Path& recording, const Path& plant, const Path& out, const std::vector<std::string>& candidates,
         int threads, const std::string& interface) {
        harness::DiagnoseRequest request;
        request.recording = input(recording);
        request.plant = input(plant);
        if (!out.empty()) request.out = out.string();
        request.fit.candidates = candidates;
        request.fit.threads = threads;
        request.interface = interface;
        std::string json;
        {
          py::gil_scoped_release released;
          json = harness::diagnose_into_folder(request, [](const std::string& line) { spdlog::info("{}", line); }).json;
        }
        py::dict result = from_json(json);
        result["out"] = request.out;
        return result;
      },
      py::arg("recording"), py::kw_only(), py::arg("plant"), py::arg("out") = "",
      py::arg("candidates") = std::vector<std::string>{}, py::arg("threads") = diagnose::Options{}.threads,
      py::arg("interface") = "",
      "what the model gets wrong in a recording, as `pta-harness diagnose`: diagnosis.json as a dict, with 'out'");

  m.def(
      "compare",
      [](const Path& a, const Path& b, const Path& out, double tolerance, const Path& scenario) {
        harness::CompareRequest request;
        request.a = input(a);
        request.b = input(b);
        if (!out.empty()) request.out = out.string();
        request.tolerance = tolerance;
        request.scenario = scenario.empty() ? "" : input(scenario);
        request.bin_dir = programs_folder();
        harness::CompareOutcome outcome;
        {
          py::gil_scoped_release released;
          const harness::InterruptsCaught interrupts;
          outcome = harness::compare_into_folder(request);
        }
        if (outcome.interrupted) raise_interrupted(request.out);
        py::dict result = from_json(harness::comparison_json(outcome.comparison).dump());
        result["out"] = request.out;
        result["worse"] = outcome.comparison.worse();
        return result;
      },
      py::arg("a"), py::arg("b"), py::kw_only(), py::arg("out") = "", py::arg("tolerance") = 0.0,
      py::arg("scenario") = "",
      "two runs, two nightlies or two controller builds (with scenario) side by side, as `pta-harness compare`: "
      "its summary.json as a dict (each scenario's testcases in A and B, 'worse'), with 'out'");

  // The harness's errors as Python's: a missing input file is a FileNotFoundError (above), bad input a ValueError
  // naming the file and the rule, a held folder pta.FolderBusy (a RuntimeError) naming its holder.
  py::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const file::FileError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const diagnose::RecordingError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  py::register_exception<harness::FolderBusy>(m, "FolderBusy", PyExc_RuntimeError);
}
