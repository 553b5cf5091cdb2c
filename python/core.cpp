// marl_run._core: the environments, their vectorised copies and whole runs, for the Python
// module (python/marl_run/__init__.py builds the PettingZoo and NumPy interfaces on these).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/evaluation.hpp"
#include "core/experiment.hpp"
#include "core/floating_point.hpp"
#include "core/observed_environment.hpp"
#include "core/vector_environment.hpp"
#include "render/frame.hpp"

namespace py = pybind11;

namespace {

using marl::Environment;

// A config file or YAML text with its overrides, resolved as `marl-run` resolves it.
marl::ExperimentSpec resolve(const std::string& config, bool is_text,
                             const std::vector<std::string>& overrides) {
  marl::ConfigDocument doc = is_text ? marl::ConfigDocument::from_string(
                                           config, "<config>", std::filesystem::current_path())
                                     : marl::ConfigDocument::from_file(config);
  for (const std::string& o : overrides) doc.apply_override(o, "override");
  const std::string name = is_text ? "python" : std::filesystem::path(config).stem().string();
  return marl::resolve_experiment(doc, name);
}

// The largest of the agents' observation sizes and action counts: the batched arrays' widths.
struct Widths {
  int observation = 0, actions = 0, state = 1;
};
int size_of(const std::vector<int>& shape) {
  int n = 1;
  for (int d : shape) n *= d;
  return n;
}
Widths widths_of(const Environment& env) {
  Widths w;
  for (int i = 0; i < env.num_agents(); ++i) {
    w.observation = std::max(w.observation, size_of(env.observation_shape(i)));
    w.actions = std::max(w.actions, env.num_actions(i));
  }
  w.state = size_of(env.state_shape());
  return w;
}

// An array's shape as Python writes it: "(3,)", "(2, 4)".
std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// The floating-point mode marl-run runs in (denormals flushed), for the calls that compute
// results; the interpreter's own mode is given back afterwards.
class MarlFloatingPoint {
 public:
  MarlFloatingPoint() : saved_(marl::floating_point_mode()) { marl::flush_denormals_to_zero(); }
  ~MarlFloatingPoint() { marl::set_floating_point_mode(saved_); }
  MarlFloatingPoint(const MarlFloatingPoint&) = delete;
  MarlFloatingPoint& operator=(const MarlFloatingPoint&) = delete;

 private:
  unsigned saved_;
};

// One environment of a config, stepped from Python: its episodes draw from the run's
// "environment" stream of the seed given to reset(), as the episodes of `marl-run` with that
// seed do.
class PyEnvironment {
 public:
  PyEnvironment(const std::string& config, bool is_text, const std::vector<std::string>& overrides)
      : spec_(resolve(config, is_text, overrides)),
        env_(marl::build_environment(spec_)),
        rng_(marl::RngStreams(spec_.seed).stream("environment")),
        rewards_(static_cast<std::size_t>(env_->num_agents())) {}

  int agents() const { return env_->num_agents(); }
  int actions(int agent) const { return env_->num_actions(check(agent)); }
  std::vector<int> observation_shape(int agent) const {
    return env_->observation_shape(check(agent));
  }
  std::vector<int> state_shape() const { return env_->state_shape(); }
  int step_limit() const { return env_->step_limit(); }
  bool forbids_masked_actions() const { return env_->forbids_masked_actions(); }
  std::uint64_t seed() const { return spec_.seed; }
  std::string type() const { return spec_.environment.type; }
  std::vector<std::string> metric_names() const { return env_->episode_metric_names(); }

  void reset(std::optional<std::uint64_t> seed) {
    MarlFloatingPoint mode;
    if (seed) rng_ = marl::RngStreams(*seed).stream("environment");
    env_->reset(rng_);
  }
  // Episode `episode` of an evaluation of the run with that seed (the config's by default), on
  // the stream that evaluation gives it.
  void reset_evaluation(std::optional<std::uint64_t> seed, std::uint64_t episode) {
    MarlFloatingPoint mode;
    rng_ = marl::evaluation_episode_stream(
        marl::RngStreams(seed.value_or(spec_.seed)).stream("evaluation"), episode);
    env_->reset(rng_);
  }
  // Rewards, terminated, truncated.
  py::tuple step(const py::array_t<int, py::array::c_style | py::array::forcecast>& actions) {
    if (actions.ndim() != 1 || actions.shape(0) != agents()) {
      throw py::value_error("step: expected one action per agent (" + std::to_string(agents()) +
                            "), got an array of shape " + shape_text(actions));
    }
    const std::span<const int> joint(actions.data(), static_cast<std::size_t>(agents()));
    for (int i = 0; i < agents(); ++i) {
      if (joint[static_cast<std::size_t>(i)] < 0 ||
          joint[static_cast<std::size_t>(i)] >= env_->num_actions(i)) {
        throw py::value_error("step: agent " + std::to_string(i) + "'s action " +
                              std::to_string(joint[static_cast<std::size_t>(i)]) +
                              " is not one of its " + std::to_string(env_->num_actions(i)) +
                              " actions");
      }
    }
    marl::StepStatus status;
    {
      MarlFloatingPoint mode;
      status = env_->step(joint, rewards_, rng_);
    }
    py::array_t<double> rewards(static_cast<py::ssize_t>(rewards_.size()));
    std::copy(rewards_.begin(), rewards_.end(), rewards.mutable_data());
    return py::make_tuple(rewards, status.terminated, status.truncated);
  }
  py::array_t<float> observe(int agent) const {
    const std::vector<int> shape = env_->observation_shape(check(agent));
    py::array_t<float> out(std::vector<py::ssize_t>(shape.begin(), shape.end()));
    env_->observe(agent, {out.mutable_data(), static_cast<std::size_t>(out.size())});
    return out;
  }
  py::array_t<float> state() const {
    const std::vector<int> shape = env_->state_shape();
    py::array_t<float> out(std::vector<py::ssize_t>(shape.begin(), shape.end()));
    env_->state({out.mutable_data(), static_cast<std::size_t>(out.size())});
    return out;
  }
  py::array_t<std::int8_t> action_mask(int agent) const {
    py::array_t<std::int8_t> out(env_->num_actions(check(agent)));
    env_->action_mask(agent, {reinterpret_cast<std::uint8_t*>(out.mutable_data()),
                              static_cast<std::size_t>(out.size())});
    return out;
  }
  std::vector<double> metrics() const {
    std::vector<double> values(env_->episode_metric_names().size());
    env_->episode_metrics(values);
    return values;
  }
  py::array_t<std::uint8_t> render(int size, bool annotate) const {
    if (!marl::render::can_render(*env_)) {
      throw py::value_error("render: marl-run draws no picture of " + spec_.environment.type);
    }
    marl::render::FrameOptions options;
    options.size = size;
    options.annotate = annotate;
    const cv::Mat bgr = marl::render::render_frame(*env_, options);
    py::array_t<std::uint8_t> rgb({bgr.rows, bgr.cols, 3});
    auto out = rgb.mutable_unchecked<3>();
    for (int y = 0; y < bgr.rows; ++y) {
      for (int x = 0; x < bgr.cols; ++x) {
        const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
        out(y, x, 0) = p[2];
        out(y, x, 1) = p[1];
        out(y, x, 2) = p[0];
      }
    }
    return rgb;
  }

 private:
  int check(int agent) const {
    if (agent < 0 || agent >= env_->num_agents()) {
      throw py::index_error("no agent " + std::to_string(agent) + " (there are " +
                            std::to_string(env_->num_agents()) + ")");
    }
    return agent;
  }
  marl::ExperimentSpec spec_;
  std::unique_ptr<Environment> env_;
  marl::Rng rng_;
  std::vector<double> rewards_;
};

// `copies` environments of a config stepped together in C++ (marl::VectorEnvironment: copy k on
// its own stream, the same episodes for any thread count), every result written into arrays
// allocated once: observations (copies x agents x the largest observation, zero-padded), the
// global states, the action masks (copies x agents x the most actions), rewards, and the
// terminated and truncated flags. A copy whose episode ended is reset within the step; its last
// observation is kept in final_observations.
class PyVectorEnvironment {
 public:
  PyVectorEnvironment(const std::string& config, bool is_text,
                      const std::vector<std::string>& overrides, int copies,
                      std::optional<std::uint64_t> seed, int threads)
      : spec_(resolve(config, is_text, overrides)) {
    if (copies < 1) throw py::value_error("VectorEnv: num_envs must be at least 1");
    if (threads < 0) throw py::value_error("VectorEnv: threads must be 0 (one per core) or more");
    const marl::ExperimentSpec* spec = &spec_;
    marl::Rng stream = marl::RngStreams(seed.value_or(spec_.seed)).stream("environment");
    {
      // As marl-run's learners collect (rl::make_copies): one copy on the stream itself, more
      // on substreams of one draw of it.
      MarlFloatingPoint mode;
      if (copies == 1) {
        single_ = marl::build_environment(spec_);
        copies_ = std::make_unique<marl::VectorEnvironment>(*single_, stream);
      } else {
        copies_ = std::make_unique<marl::VectorEnvironment>(
            [spec] { return marl::build_environment(*spec); }, copies, stream.next_u64(), threads);
      }
    }
    const Widths w = widths_of(copies_->env(0));
    widths_ = w;
    const auto K = static_cast<py::ssize_t>(copies),
               n = static_cast<py::ssize_t>(copies_->agents());
    observations_ = py::array_t<float>({K, n, static_cast<py::ssize_t>(w.observation)});
    final_observations_ = py::array_t<float>(observations_.request().shape);
    states_ = py::array_t<float>({K, static_cast<py::ssize_t>(w.state)});
    masks_ = py::array_t<std::int8_t>({K, n, static_cast<py::ssize_t>(w.actions)});
    rewards_ = py::array_t<double>({K, n});
    terminated_ = py::array_t<bool>(K);
    truncated_ = py::array_t<bool>(K);
    joints_.resize(static_cast<std::size_t>(K * n));
    for (int i = 0; i < copies_->agents(); ++i) actions_.push_back(copies_->env(0).num_actions(i));
    status_.resize(static_cast<std::size_t>(K));
    // The arrays' memory, read and written without the interpreter's lock.
    observations_data_ = observations_.mutable_data();
    final_data_ = final_observations_.mutable_data();
    states_data_ = states_.mutable_data();
    masks_data_ = reinterpret_cast<std::uint8_t*>(masks_.mutable_data());
    rewards_data_ = rewards_.mutable_data();
    terminated_data_ = terminated_.mutable_data();
    truncated_data_ = truncated_.mutable_data();
    std::fill_n(final_data_, final_observations_.size(), 0.0f);
  }

  int size() const { return copies_->size(); }
  int agents() const { return copies_->agents(); }
  int threads() const { return copies_->threads(); }

  void reset() {
    py::gil_scoped_release free;
    MarlFloatingPoint mode;
    copies_->reset();
    std::fill_n(terminated_data_, size(), false);
    std::fill_n(truncated_data_, size(), false);
    std::fill_n(rewards_data_, static_cast<std::size_t>(size() * agents()), 0.0);
    read_all();
  }

  void step(const py::array& actions) {
    const auto K = static_cast<std::size_t>(size()), n = static_cast<std::size_t>(agents());
    if (actions.ndim() != 2 || static_cast<std::size_t>(actions.shape(0)) != K ||
        static_cast<std::size_t>(actions.shape(1)) != n) {
      throw py::value_error("VectorEnv.step: expected actions of shape (" + std::to_string(K) +
                            ", " + std::to_string(n) + ")");
    }
    // NumPy's integers as they come (a policy's argmax is int64), read once into the joints.
    const char kind = actions.dtype().kind();
    const auto width = actions.dtype().itemsize();
    if ((kind == 'i' || kind == 'u') && (width == 4 || width == 8) &&
        (actions.flags() & py::array::c_style)) {
      if (width == 8) {
        take_actions(static_cast<const std::int64_t*>(actions.data()));
      } else {
        take_actions(static_cast<const std::int32_t*>(actions.data()));
      }
    } else {
      const auto converted =
          py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(actions);
      if (!converted) throw py::value_error("VectorEnv.step: actions must be integers");
      take_actions(converted.data());
    }
    py::gil_scoped_release free;
    MarlFloatingPoint mode;
    advance();
  }

  // The benchmarks' baseline: `steps` steps of every copy with each agent taking its first
  // valid action, the work step() does (the same reads into the same arrays) without Python;
  // returns the seconds taken.
  double step_first_valid(long long steps) {
    py::gil_scoped_release free;
    MarlFloatingPoint mode;
    const auto start = std::chrono::steady_clock::now();
    for (long long t = 0; t < steps; ++t) {
      first_valid_into(joints_.data());
      advance();
    }
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  // The same choice into `out` (copies x agents int64): the benchmarks' policy of one call, whose
  // actions a Python loop then gives to step().
  void first_valid(py::array& out) const {
    // Written in place: an array of another type or layout would be converted into a copy.
    if (out.dtype().kind() != 'i' || out.dtype().itemsize() != 8 ||
        !(out.flags() & py::array::c_style) || !out.writeable() ||
        out.size() != static_cast<py::ssize_t>(joints_.size())) {
      throw py::value_error("first_valid: expected a writeable int64 array of copies x agents");
    }
    first_valid_into(static_cast<std::int64_t*>(out.mutable_data()));
  }

  py::array_t<float> observations() const { return observations_; }
  py::array_t<float> final_observations() const { return final_observations_; }
  py::array_t<float> states() const { return states_; }
  py::array_t<std::int8_t> masks() const { return masks_; }
  py::array_t<double> rewards() const { return rewards_; }
  py::array_t<bool> terminated() const { return terminated_; }
  py::array_t<bool> truncated() const { return truncated_; }

 private:
  // Each agent's first valid action in every copy, copy-major.
  template <class T>
  void first_valid_into(T* out) const {
    const auto A = static_cast<std::size_t>(widths_.actions);
    for (std::size_t c = 0; c < joints_.size(); ++c) {
      const std::uint8_t* m = masks_data_ + c * A;
      out[c] = static_cast<T>((std::find(m, m + A, std::uint8_t{1}) - m) % static_cast<int>(A));
    }
  }
  template <class T>
  void take_actions(const T* a) {
    const auto K = static_cast<std::size_t>(size()), n = static_cast<std::size_t>(agents());
    for (std::size_t k = 0; k < K; ++k) {
      for (std::size_t i = 0; i < n; ++i) {
        const T action = a[k * n + i];
        if (action < 0 || action >= static_cast<T>(actions_[i])) {
          throw py::value_error("VectorEnv.step: copy " + std::to_string(k) + ", agent " +
                                std::to_string(i) + ": action " + std::to_string(action) +
                                " is not one of its " + std::to_string(actions_[i]) + " actions");
        }
        joints_[k * n + i] = static_cast<int>(action);
      }
    }
  }
  // Steps every copy with joints_, resets the copies that ended (their last observations kept)
  // and reads every copy into the arrays.
  void advance() {
    const auto K = static_cast<std::size_t>(size()), n = static_cast<std::size_t>(agents());
    copies_->step(joints_, {rewards_data_, K * n}, status_);
    bool any = false;
    for (std::size_t k = 0; k < K; ++k) {
      terminated_data_[k] = status_[k].terminated;
      truncated_data_[k] = status_[k].truncated;
      if (status_[k].terminated || status_[k].truncated) {
        read_observations(static_cast<int>(k), final_data_);
        any = true;
      }
    }
    if (any) copies_->reset_finished(status_);
    read_all();
  }
  void read_observations(int k, float* base) {
    const auto n = static_cast<std::size_t>(agents());
    const auto d = static_cast<std::size_t>(widths_.observation);
    const Environment& env = copies_->env(k);
    for (std::size_t i = 0; i < n; ++i) {
      float* out = base + (static_cast<std::size_t>(k) * n + i) * d;
      const auto size =
          static_cast<std::size_t>(size_of(env.observation_shape(static_cast<int>(i))));
      std::fill(out + size, out + d, 0.0f);
      env.observe(static_cast<int>(i), {out, size});
    }
  }
  void read_all() {
    const auto n = static_cast<std::size_t>(agents());
    const auto A = static_cast<std::size_t>(widths_.actions);
    const auto S = static_cast<std::size_t>(widths_.state);
    for (int k = 0; k < size(); ++k) {
      const Environment& env = copies_->env(k);
      read_observations(k, observations_data_);
      env.state({states_data_ + static_cast<std::size_t>(k) * S, S});
      for (std::size_t i = 0; i < n; ++i) {
        std::uint8_t* m = masks_data_ + (static_cast<std::size_t>(k) * n + i) * A;
        const auto actions = static_cast<std::size_t>(env.num_actions(static_cast<int>(i)));
        std::fill(m + actions, m + A, std::uint8_t{0});
        env.action_mask(static_cast<int>(i), {m, actions});
      }
    }
  }

  marl::ExperimentSpec spec_;
  std::unique_ptr<Environment> single_;  ///< the one copy, where there is one
  std::unique_ptr<marl::VectorEnvironment> copies_;
  Widths widths_;
  py::array_t<float> observations_, final_observations_, states_;
  py::array_t<std::int8_t> masks_;
  py::array_t<double> rewards_;
  py::array_t<bool> terminated_, truncated_;
  float *observations_data_ = nullptr, *final_data_ = nullptr, *states_data_ = nullptr;
  std::uint8_t* masks_data_ = nullptr;
  double* rewards_data_ = nullptr;
  bool *terminated_data_ = nullptr, *truncated_data_ = nullptr;
  std::vector<int> joints_;
  std::vector<int> actions_;  ///< each agent's number of actions (the same in every copy)
  std::vector<marl::StepStatus> status_;
};

// A completed run's saved greedy policy acting on arrays: each agent's observation (its
// observation_shape's numbers) and action mask (its number of actions, nonzero where valid),
// and the global state for a policy that reads it; the actions, the run's own for that input.
class PyPolicy {
 public:
  explicit PyPolicy(const std::string& run_dir) : saved_(marl::load_saved_policy(run_dir)) {}

  int agents() const { return saved_.env->num_agents(); }
  int actions(int agent) const { return saved_.observed->num_actions(check(agent)); }
  std::vector<int> observation_shape(int agent) const {
    return saved_.observed->observation_shape(check(agent));
  }
  std::vector<int> state_shape() const { return saved_.observed->state_shape(); }
  bool reads_state() const { return saved_.policy.reads_state; }
  bool has_memory() const { return static_cast<bool>(saved_.policy.episode_start); }
  std::string algorithm() const { return saved_.spec.algorithm.type; }
  std::uint64_t seed() const { return saved_.spec.seed; }
  int evaluation_episodes() const { return saved_.spec.evaluation.episodes; }

  void reset() {
    if (saved_.policy.episode_start) saved_.policy.episode_start();
  }

  py::array_t<int> act(
      const std::vector<py::array_t<float, py::array::c_style | py::array::forcecast>>&
          observations,
      const std::vector<py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>>&
          masks,
      const std::optional<py::array_t<float, py::array::c_style | py::array::forcecast>>& state) {
    marl::ObservedEnvironment& seen = *saved_.observed;
    const int n = agents();
    if (static_cast<int>(observations.size()) != n || static_cast<int>(masks.size()) != n) {
      throw py::value_error("act: expected an observation and a mask for each of the " +
                            std::to_string(n) + " agents, got " +
                            std::to_string(observations.size()) + " and " +
                            std::to_string(masks.size()));
    }
    for (int i = 0; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const std::span<float> into = seen.observation(i);
      if (static_cast<std::size_t>(observations[ui].size()) != into.size()) {
        throw py::value_error("act: agent " + std::to_string(i) + "'s observation has shape " +
                              shape_text(observations[ui]) + "; its observations have " +
                              std::to_string(into.size()) + " numbers");
      }
      std::copy_n(observations[ui].data(), into.size(), into.begin());
      const std::span<std::uint8_t> mask = seen.mask(i);
      if (static_cast<std::size_t>(masks[ui].size()) != mask.size()) {
        throw py::value_error("act: agent " + std::to_string(i) + "'s mask has shape " +
                              shape_text(masks[ui]) + "; it has " + std::to_string(mask.size()) +
                              " actions");
      }
      bool any = false;
      for (std::size_t a = 0; a < mask.size(); ++a) {
        mask[a] = masks[ui].data()[a] != 0 ? 1 : 0;
        any = any || mask[a];
      }
      if (!any)
        throw py::value_error("act: agent " + std::to_string(i) + "'s mask allows no action");
    }
    if (state) {
      const std::span<float> into = seen.global_state();
      if (static_cast<std::size_t>(state->size()) != into.size()) {
        throw py::value_error("act: the state has shape " + shape_text(*state) +
                              "; the environment's has " + std::to_string(into.size()) +
                              " numbers");
      }
      std::copy_n(state->data(), into.size(), into.begin());
    } else if (saved_.policy.reads_state) {
      throw py::value_error("act: this " + algorithm() +
                            " policy acts on the global state; pass state=env.state()");
    }
    py::array_t<int> joint(n);
    MarlFloatingPoint mode;
    saved_.policy.act(seen, {joint.mutable_data(), static_cast<std::size_t>(n)});
    return joint;
  }

 private:
  int check(int agent) const {
    if (agent < 0 || agent >= agents()) {
      throw py::index_error("no agent " + std::to_string(agent) + " (there are " +
                            std::to_string(agents()) + ")");
    }
    return agent;
  }

  marl::SavedRunPolicy saved_;
};

// A whole run, as `marl-run CONFIG OVERRIDES --out OUT --quiet` makes it; returns its folder.
std::string run(const std::string& config, bool is_text, const std::vector<std::string>& overrides,
                std::optional<std::string> out) {
  const marl::ExperimentSpec spec = resolve(config, is_text, overrides);
  marl::RunOptions options;
  if (out) options.out_dir = *out;
  py::gil_scoped_release free;
  MarlFloatingPoint mode;
  return marl::run_experiment(spec, options).run_dir.string();
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "marl-run's environments and runs (the marl_run package builds on these)";
  // Bad input is a ValueError with marl-run's one line (file, line and key); a run that diverged
  // or failed is a RuntimeError.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const marl::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const marl::Divergence& e) {
      PyErr_SetString(PyExc_RuntimeError, (std::string("the run ") + e.what()).c_str());
    }
  });

  py::class_<PyEnvironment>(m, "Environment")
      .def(py::init<const std::string&, bool, const std::vector<std::string>&>(), py::arg("config"),
           py::arg("is_text"), py::arg("overrides"))
      .def_property_readonly("agents", &PyEnvironment::agents)
      .def_property_readonly("state_shape", &PyEnvironment::state_shape)
      .def_property_readonly("step_limit", &PyEnvironment::step_limit)
      .def_property_readonly("forbids_masked_actions", &PyEnvironment::forbids_masked_actions)
      .def_property_readonly("seed", &PyEnvironment::seed)
      .def_property_readonly("type", &PyEnvironment::type)
      .def_property_readonly("metric_names", &PyEnvironment::metric_names)
      .def("actions", &PyEnvironment::actions)
      .def("observation_shape", &PyEnvironment::observation_shape)
      .def("reset", &PyEnvironment::reset, py::arg("seed") = py::none())
      .def("reset_evaluation", &PyEnvironment::reset_evaluation, py::arg("seed"),
           py::arg("episode"))
      .def("step", &PyEnvironment::step)
      .def("observe", &PyEnvironment::observe)
      .def("state", &PyEnvironment::state)
      .def("action_mask", &PyEnvironment::action_mask)
      .def("metrics", &PyEnvironment::metrics)
      .def("render", &PyEnvironment::render, py::arg("size") = 480, py::arg("annotate") = true);

  py::class_<PyVectorEnvironment>(m, "VectorEnvironment")
      .def(py::init<const std::string&, bool, const std::vector<std::string>&, int,
                    std::optional<std::uint64_t>, int>(),
           py::arg("config"), py::arg("is_text"), py::arg("overrides"), py::arg("copies"),
           py::arg("seed"), py::arg("threads"))
      .def_property_readonly("size", &PyVectorEnvironment::size)
      .def_property_readonly("agents", &PyVectorEnvironment::agents)
      .def_property_readonly("threads", &PyVectorEnvironment::threads)
      .def("reset", &PyVectorEnvironment::reset)
      .def("step", &PyVectorEnvironment::step)
      .def("step_first_valid", &PyVectorEnvironment::step_first_valid)
      .def("first_valid", &PyVectorEnvironment::first_valid)
      .def_property_readonly("observations", &PyVectorEnvironment::observations)
      .def_property_readonly("final_observations", &PyVectorEnvironment::final_observations)
      .def_property_readonly("states", &PyVectorEnvironment::states)
      .def_property_readonly("masks", &PyVectorEnvironment::masks)
      .def_property_readonly("rewards", &PyVectorEnvironment::rewards)
      .def_property_readonly("terminated", &PyVectorEnvironment::terminated)
      .def_property_readonly("truncated", &PyVectorEnvironment::truncated);

  py::class_<PyPolicy>(m, "Policy")
      .def(py::init<const std::string&>(), py::arg("run_dir"))
      .def_property_readonly("agents", &PyPolicy::agents)
      .def_property_readonly("state_shape", &PyPolicy::state_shape)
      .def_property_readonly("reads_state", &PyPolicy::reads_state)
      .def_property_readonly("has_memory", &PyPolicy::has_memory)
      .def_property_readonly("algorithm", &PyPolicy::algorithm)
      .def_property_readonly("seed", &PyPolicy::seed)
      .def_property_readonly("evaluation_episodes", &PyPolicy::evaluation_episodes)
      .def("actions", &PyPolicy::actions)
      .def("observation_shape", &PyPolicy::observation_shape)
      .def("reset", &PyPolicy::reset)
      .def("act", &PyPolicy::act, py::arg("observations"), py::arg("masks"),
           py::arg("state") = py::none());

  m.def("run", &run, py::arg("config"), py::arg("is_text"), py::arg("overrides"),
        py::arg("out") = py::none());
}
