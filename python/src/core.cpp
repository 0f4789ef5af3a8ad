// salamander._core: the Python face of libsalamander's Trial (issue 14). The pure-Python part
// of the package (python/salamander/__init__.py) re-exports these names.
//
// Arrays handed to Python are copies (NumPy arrays owning their data): a trial's buffers change
// at every step and a view would silently change under the caller.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "salamander/salamander.hpp"

namespace py = pybind11;
using namespace salamander;

namespace {

py::array_t<double> Array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}
template <size_t N>
py::array_t<double> Array(const std::array<double, N>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(N));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}
template <size_t N>
py::array_t<bool> Flags(const std::array<uint8_t, N>& v) {
  py::array_t<bool> a(static_cast<py::ssize_t>(N));
  for (size_t i = 0; i < N; ++i) a.mutable_data()[i] = v[i] != 0;
  return a;
}

py::dict SensorsDict(const Sensors& s) {
  py::dict d;
  d["time_s"] = s.time_s;
  d["joint_angle_rad"] = Array(s.joint_angle_rad);
  d["joint_rate_rad_s"] = Array(s.joint_rate_rad_s);
  d["com_m"] = Array(s.com_m);
  d["com_velocity_m_s"] = Array(s.com_velocity_m_s);
  d["heading_rad"] = s.heading_rad;
  d["foot_force_N"] = Array(s.foot_force_N);
  d["foot_down"] = Flags(s.foot_down);
  return d;
}

// Samples as arrays with one row per sample (n = number of samples).
py::dict SamplesDict(const std::vector<Sample>& samples) {
  const auto n = static_cast<py::ssize_t>(samples.size());
  const py::ssize_t nseg = n ? static_cast<py::ssize_t>(samples[0].segments.size()) : 0;
  const py::ssize_t nj = n ? static_cast<py::ssize_t>(samples[0].joint_angle_rad.size()) : 0;
  const py::ssize_t nm = n ? static_cast<py::ssize_t>(samples[0].activation.size()) : 0;
  py::array_t<int64_t> utime(n);
  py::array_t<double> time(n), com({n, py::ssize_t{3}}), vel({n, py::ssize_t{3}}), heading(n), ff({n, py::ssize_t{4}}),
      work(n), ke(n), lowest(n), pos({n, nseg, py::ssize_t{3}}), quat({n, nseg, py::ssize_t{4}}), ja({n, nj}),
      jr({n, nj}), act({n, nm});
  py::array_t<bool> fd({n, py::ssize_t{4}});
  for (py::ssize_t i = 0; i < n; ++i) {
    const Sample& s = samples[static_cast<size_t>(i)];
    if (static_cast<py::ssize_t>(s.segments.size()) != nseg || static_cast<py::ssize_t>(s.joint_angle_rad.size()) != nj ||
        static_cast<py::ssize_t>(s.activation.size()) != nm)
      throw std::runtime_error("samples of different shapes");
    utime.mutable_at(i) = s.utime;
    time.mutable_at(i) = s.time_s;
    heading.mutable_at(i) = s.heading_rad;
    work.mutable_at(i) = s.muscle_work_J;
    ke.mutable_at(i) = s.kinetic_energy_J;
    lowest.mutable_at(i) = s.lowest_body_z_m;
    for (py::ssize_t k = 0; k < 3; ++k) {
      com.mutable_at(i, k) = s.com_m[static_cast<size_t>(k)];
      vel.mutable_at(i, k) = s.com_velocity_m_s[static_cast<size_t>(k)];
    }
    for (py::ssize_t k = 0; k < 4; ++k) {
      ff.mutable_at(i, k) = s.foot_force_N[static_cast<size_t>(k)];
      fd.mutable_at(i, k) = s.foot_down[static_cast<size_t>(k)] != 0;
    }
    for (py::ssize_t g = 0; g < nseg; ++g) {
      const SegmentPose& p = s.segments[static_cast<size_t>(g)];
      for (py::ssize_t k = 0; k < 3; ++k) pos.mutable_at(i, g, k) = p.position_m[static_cast<size_t>(k)];
      for (py::ssize_t k = 0; k < 4; ++k) quat.mutable_at(i, g, k) = p.quaternion[static_cast<size_t>(k)];
    }
    for (py::ssize_t j = 0; j < nj; ++j) {
      ja.mutable_at(i, j) = s.joint_angle_rad[static_cast<size_t>(j)];
      jr.mutable_at(i, j) = s.joint_rate_rad_s[static_cast<size_t>(j)];
    }
    for (py::ssize_t m = 0; m < nm; ++m) act.mutable_at(i, m) = s.activation[static_cast<size_t>(m)];
  }
  py::dict d;
  d["utime"] = utime;
  d["time_s"] = time;
  d["com_m"] = com;
  d["com_velocity_m_s"] = vel;
  d["heading_rad"] = heading;
  d["foot_force_N"] = ff;
  d["foot_down"] = fd;
  d["segment_position_m"] = pos;
  d["segment_quaternion"] = quat;
  d["joint_angle_rad"] = ja;
  d["joint_rate_rad_s"] = jr;
  d["activation"] = act;
  d["muscle_work_J"] = work;
  d["kinetic_energy_J"] = ke;
  d["lowest_body_z_m"] = lowest;
  return d;
}

py::dict MetricsDict(const TrialResult& r) {
  py::dict d;
  d["status"] = r.status;
  d["diagnosis"] = r.diagnosis;
  d["sim_time_s"] = r.sim_time_s;
  d["wall_s"] = r.wall_s;
  d["real_time_factor"] = r.real_time_factor;
  if (!r.has_metrics) {
    d["metrics"] = py::none();
    return d;
  }
  // The summary's JSON (stable keys, null for undefined values), parsed by Python's json.
  d["metrics"] = py::module_::import("json").attr("loads")(
      MetricsToJson(r.metrics, r.sim_time_s, r.status, r.real_time_factor));
  return d;
}

// A controller written in Python: a callable given the sensors (a dict of floats and NumPy
// arrays) that returns one activation per muscle. Its output goes through the trial's checks
// (count, [0, 1], NaN) like a plugin's; an exception it raises ends the trial as
// controller_failed with the exception's text.
class PythonController : public Controller {
 public:
  PythonController(py::object fn, std::string name) : fn_(std::move(fn)), name_(std::move(name)) {}
  ~PythonController() override {
    py::gil_scoped_acquire gil;
    fn_ = py::object();
  }
  void Step(const Sensors& s, std::vector<double>& act) override {
    py::gil_scoped_acquire gil;
    try {
      py::object out = fn_(SensorsDict(s));
      auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(out);
      if (!a || a.ndim() != 1)
        throw ControllerError("Python controller '" + name_ + "' returned " +
                              std::string(py::str(py::type::of(out).attr("__name__"))) +
                              "; expected a sequence of " + std::to_string(act.size()) + " numbers");
      act.assign(a.data(), a.data() + a.size());
    } catch (py::error_already_set& e) {
      throw ControllerError("Python controller '" + name_ + "' raised " + e.what());
    }
  }
  // The callable's `gait_period_s` attribute, if it has one (the metrics cut cycles by it).
  ControllerGait Gait() const override {
    py::gil_scoped_acquire gil;
    ControllerGait g;
    if (py::hasattr(fn_, "gait_period_s")) {
      try {
        g.period_s = fn_.attr("gait_period_s").cast<double>();
      } catch (const py::error_already_set& e) {
        throw ControllerError("Python controller '" + name_ + "': gait_period_s is not a number: " + e.what());
      } catch (const py::cast_error&) {
        throw ControllerError("Python controller '" + name_ + "': gait_period_s is not a number");
      }
      if (!(std::isfinite(g.period_s) && g.period_s >= 0))
        throw ControllerError("Python controller '" + name_ + "': gait_period_s must be a number >= 0");
    }
    return g;
  }
  std::string name() const override { return name_; }

 private:
  py::object fn_;
  std::string name_;
};

class PyTrial {
 public:
  PyTrial(std::string config, std::vector<std::string> sets, std::string model, py::object controller,
          std::optional<std::string> seed, std::optional<std::string> duration_s, std::optional<std::string> log,
          std::vector<std::string> model_sets)
      : controller_obj_(std::move(controller)), log_(log.value_or("")) {
    spec_.config = std::move(config);
    spec_.sets = std::move(sets);
    spec_.model = std::move(model);
    spec_.model_sets = std::move(model_sets);
    if (seed) spec_.seed = *seed;
    if (duration_s) spec_.duration_s = *duration_s;
    if (py::isinstance<py::str>(controller_obj_)) spec_.controller = controller_obj_.cast<std::string>();
    Build();
  }
  ~PyTrial() { Release(); }

  py::dict Reset(std::optional<std::string> seed) {
    if (seed) spec_.seed = *seed;
    Release();
    Build();
    return GetSensors();
  }
  bool Step(std::optional<std::vector<double>> activations) {
    Trial& t = Get();
    if (activations) {
      py::gil_scoped_release nogil;
      return t.Step(*activations);
    }
    py::gil_scoped_release nogil;
    return t.Step();
  }
  py::dict Run() {
    Trial& t = Get();
    {
      py::gil_scoped_release nogil;
      t.Run();
    }
    return Finish();
  }
  py::dict Finish() {
    Trial& t = Get();
    const TrialResult* r = nullptr;
    {
      py::gil_scoped_release nogil;
      r = &t.Finish();
    }
    return MetricsDict(*r);
  }
  py::dict GetSensors() const { return SensorsDict(Get().simulation().CurrentSensors()); }
  py::dict Samples() const { return SamplesDict(Get().samples()); }
  py::dict State() const {
    const salamander::Sample s = Get().simulation().CurrentSample();
    py::dict d;
    d["time_s"] = s.time_s;
    d["joint_angle_rad"] = Array(s.joint_angle_rad);
    d["joint_rate_rad_s"] = Array(s.joint_rate_rad_s);
    const py::ssize_t n = static_cast<py::ssize_t>(s.segments.size());
    py::array_t<double> pos({n, py::ssize_t{3}}), quat({n, py::ssize_t{4}});
    for (py::ssize_t g = 0; g < n; ++g) {
      for (py::ssize_t k = 0; k < 3; ++k) pos.mutable_at(g, k) = s.segments[static_cast<size_t>(g)].position_m[static_cast<size_t>(k)];
      for (py::ssize_t k = 0; k < 4; ++k) quat.mutable_at(g, k) = s.segments[static_cast<size_t>(g)].quaternion[static_cast<size_t>(k)];
    }
    d["segment_position_m"] = pos;
    d["segment_quaternion"] = quat;
    d["com_m"] = Array(s.com_m);
    d["com_velocity_m_s"] = Array(s.com_velocity_m_s);
    d["heading_rad"] = s.heading_rad;
    d["foot_force_N"] = Array(s.foot_force_N);
    d["foot_down"] = Flags(s.foot_down);
    d["body_contact_force_N"] = Array(s.body_contact_force_N);
    return d;
  }

  double time_s() const { return Get().simulation().time_s(); }
  int64_t tick() const { return Get().simulation().tick(); }
  int64_t num_ticks() const { return Get().num_ticks(); }
  bool done() const { return Get().done(); }
  std::string status() const { return Get().status(); }
  std::string diagnosis() const { return Get().diagnosis(); }
  std::vector<std::string> muscle_names() const { return Get().simulation().muscle_names(); }
  std::vector<std::string> joint_names() const { return Get().simulation().joint_names(); }
  std::vector<std::string> segment_names() const { return Get().simulation().segment_names(); }
  std::string config_path() const { return resolved_->config_path; }
  std::string model_hash() const { return resolved_->model_identity.hash; }
  // None when the paper's model is not installed here (not compared).
  py::object model_changes() const {
    const ModelIdentity& id = resolved_->model_identity;
    return id.compared ? py::cast(id.changes) : py::none();
  }
  std::string config_text() const { return resolved_->config.root.Dump(); }
  std::string controller_name() const { return controller_->name(); }
  uint64_t seed() const { return resolved_->config.sim.seed; }

 private:
  Trial& Get() const {
    if (!trial_) throw std::logic_error("the trial was not built");
    return *trial_;
  }
  void Release() {
    trial_.reset();
    observer_.reset();
    writer_.reset();
    controller_.reset();
    resolved_.reset();
  }
  void Build() {
    resolved_ = std::make_unique<ResolvedTrial>(ResolveTrial(spec_));
    const TrialConfig& cfg = resolved_->config;
    if (!controller_obj_.is_none() && !py::isinstance<py::str>(controller_obj_)) {
      if (!PyCallable_Check(controller_obj_.ptr()))
        throw std::invalid_argument("controller: expected None, a plugin name or path, or a callable; found " +
                                    std::string(py::str(py::type::of(controller_obj_).attr("__name__"))));
      std::string name = "python";
      if (py::hasattr(controller_obj_, "__name__")) name = py::str(controller_obj_.attr("__name__"));
      controller_ = std::make_unique<PythonController>(controller_obj_, name);
    } else {
      controller_ = LoadTrialPlugin(cfg);
    }
    TrialOptions opt;
    if (!log_.empty()) {
      writer_ = std::make_unique<TelemetryWriter>("", log_, cfg.channel_prefix);
      observer_ = std::make_unique<TelemetryObserver>(writer_.get());
      opt.observers.push_back(observer_.get());
    }
    trial_ = std::make_unique<Trial>(cfg, resolved_->model, *controller_, opt);
  }

  TrialSpec spec_;
  py::object controller_obj_;
  std::string log_;
  std::unique_ptr<ResolvedTrial> resolved_;
  std::unique_ptr<Controller> controller_;
  std::unique_ptr<TelemetryWriter> writer_;
  std::unique_ptr<TelemetryObserver> observer_;
  std::unique_ptr<Trial> trial_;
};

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "libsalamander's Trial for Python (see docs/python.md)";
  m.attr("__version__") = LibraryVersion();
  // The trial statuses, in salamander::TrialStatus order (salamander.log.END_STATUSES equals it).
  py::tuple statuses(AllTrialStatuses().size());
  for (size_t i = 0; i < AllTrialStatuses().size(); ++i) statuses[i] = StatusName(AllTrialStatuses()[i]);
  m.attr("STATUSES") = statuses;

  static py::exception<ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  static py::exception<PluginError> plugin_error(m, "PluginError", PyExc_RuntimeError);
  static py::exception<ControllerError> controller_error(m, "ControllerError", PyExc_RuntimeError);
  static py::exception<TelemetryError> telemetry_error(m, "TelemetryError", PyExc_RuntimeError);
  static py::exception<DivergenceError> divergence_error(m, "DivergenceError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      config_error(e.Report().c_str());
    } catch (const PluginError& e) {
      plugin_error(e.what());
    } catch (const ControllerError& e) {
      controller_error(e.what());
    } catch (const TelemetryError& e) {
      telemetry_error(e.what());
    } catch (const DivergenceError& e) {
      divergence_error(e.what());
    }
  });

  py::class_<PyTrial>(m, "Trial", R"(One trial of the salamander model, stepped from Python.

Trial(config, sets=[], model="model/salamander", controller=None, seed=None, duration_s=None,
      log=None)

config      a trial name (walking, swimming, ...) or a path, as salamander-sim --config
sets        "key=value" overrides, as --set, in order
controller  None: the config's plugin; a plugin name or path; or a callable given the sensors
            (a dict) and returning one activation per muscle (trial.muscle_names order)
seed        an integer (overrides trial.seed); duration_s overrides trial.duration_s
log         write an LCM log of the trial, as salamander-sim --log
model_sets  "key=value" overrides of the model, as --model-set (model_hash and model_changes
            tell a variant from the paper's model))")
      .def(py::init([](std::string config, std::vector<std::string> sets, std::string model, py::object controller,
                       py::object seed, py::object duration_s, std::optional<std::string> log,
                       std::vector<std::string> model_sets) {
             std::optional<std::string> seed_text, duration_text;
             if (!seed.is_none()) seed_text = std::string(py::str(seed));
             // Python's shortest round-trip text of the number, as a user would write it.
             if (!duration_s.is_none()) duration_text = std::string(py::str(py::float_(duration_s)));
             return std::make_unique<PyTrial>(std::move(config), std::move(sets), std::move(model),
                                              std::move(controller), seed_text, duration_text, std::move(log),
                                              std::move(model_sets));
           }),
           py::arg("config"), py::arg("sets") = std::vector<std::string>{}, py::arg("model") = "model/salamander",
           py::arg("controller") = py::none(), py::arg("seed") = py::none(), py::arg("duration_s") = py::none(),
           py::arg("log") = py::none(), py::arg("model_sets") = std::vector<std::string>{})
      .def(
          "reset",
          [](PyTrial& t, py::object seed) {
            std::optional<std::string> s;
            if (!seed.is_none()) s = std::string(py::str(seed));
            return t.Reset(s);
          },
          py::arg("seed") = py::none(),
          "Builds the trial again from its start (with a new seed if given); returns the sensors.")
      .def("step", &PyTrial::Step, py::arg("activations") = py::none(),
           "One control tick: the controller's activations, or the ones given (one per muscle, in [0, 1]). "
           "False once the trial has ended.")
      .def("run", &PyTrial::Run, "Steps to the end (the GIL released); returns the result.")
      .def("finish", &PyTrial::Finish, "Ends the trial where it is; returns the result (status, metrics).")
      .def("sensors", &PyTrial::GetSensors, "What the controller senses now (dict of floats and arrays).")
      .def("state", &PyTrial::State, "The body now: joints, segment poses, COM, contacts (copies).")
      .def("samples", &PyTrial::Samples, "Every recorded sample, as arrays with one row per sample (copies).")
      .def_property_readonly("time_s", &PyTrial::time_s)
      .def_property_readonly("tick", &PyTrial::tick)
      .def_property_readonly("num_ticks", &PyTrial::num_ticks)
      .def_property_readonly("done", &PyTrial::done)
      .def_property_readonly("status", &PyTrial::status)
      .def_property_readonly("diagnosis", &PyTrial::diagnosis)
      .def_property_readonly("muscle_names", &PyTrial::muscle_names)
      .def_property_readonly("joint_names", &PyTrial::joint_names)
      .def_property_readonly("segment_names", &PyTrial::segment_names)
      .def_property_readonly("config_path", &PyTrial::config_path)
      .def_property_readonly("model_hash", &PyTrial::model_hash, "The hash of the model's values (ModelHash).")
      .def_property_readonly("model_changes", &PyTrial::model_changes,
                             "The model values (ModelText names) that differ from the paper's model (empty: the "
                             "paper's; None: the paper's model is not installed here).")
      .def_property_readonly("config_text", &PyTrial::config_text)
      .def_property_readonly("controller_name", &PyTrial::controller_name)
      .def_property_readonly("seed", &PyTrial::seed);
}
