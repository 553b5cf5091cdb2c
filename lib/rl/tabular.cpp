#include "rl/tabular.hpp"

#include "core/parallel.hpp"

#include <fstream>
#include <map>

#include "core/error.hpp"

#include <algorithm>
#include <sstream>

#include <climits>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include "core/algorithm.hpp"
#include "core/memory.hpp"
#include "core/text.hpp"

namespace marl::rl {

namespace {

// The rows of a run of states, compiled into buffers of their own; appended to the model in
// state order, so the model is the same bytes whichever thread compiled which run.
struct CompiledRows {
  std::vector<int> outcomes;  // per row
  std::vector<int> next_state;
  std::vector<double> probability, expected_reward;
  std::vector<unsigned char> terminal, valid;

  void compile(const TabularModel& model, int first, int last, std::vector<Transition>& out) {
    const int A = model.num_actions();
    outcomes.clear();
    next_state.clear();
    probability.clear();
    expected_reward.clear();
    terminal.clear();
    valid.clear();
    for (int s = first; s < last; ++s) {
      const bool is_terminal = model.is_terminal(s);
      terminal.push_back(is_terminal ? 1 : 0);
      int valid_actions = 0;
      for (int a = 0; a < A; ++a) {
        if (!is_terminal && !model.action_valid(s, a)) {
          // A forbidden action has no outcomes: nothing can take it, so nothing reads them.
          valid.push_back(0);
          outcomes.push_back(0);
          expected_reward.push_back(0.0);
          continue;
        }
        valid.push_back(1);
        ++valid_actions;
        model.transitions(s, a, out);
        double total = 0, reward = 0;
        for (const auto& t : out) {
          if (t.next_state < 0 || t.next_state >= model.num_states() || !(t.probability >= 0)) {
            throw std::logic_error("invalid transition from state " + std::to_string(s));
          }
          next_state.push_back(t.next_state);
          probability.push_back(t.probability);
          total += t.probability;
          reward += t.probability * t.reward;
        }
        if (std::fabs(total - 1.0) > 1e-9) {
          throw std::logic_error("transitions of state " + std::to_string(s) + ", action " +
                                 std::to_string(a) + " sum to " + std::to_string(total));
        }
        outcomes.push_back(static_cast<int>(out.size()));
        expected_reward.push_back(reward);
      }
      if (valid_actions == 0) {
        throw std::logic_error("state " + std::to_string(s) +
                               " is not terminal but has no valid action");
      }
    }
  }

  void append_to(CompiledModel& m, std::vector<unsigned char>& valid_rows,
                 bool& any_invalid) const {
    if (m.next_state.size() + next_state.size() > static_cast<std::size_t>(INT_MAX)) {
      throw std::length_error("the compiled model has more than 2^31 - 1 outcomes");
    }
    int begin = static_cast<int>(m.next_state.size());
    for (const int k : outcomes) {
      m.row_begin.push_back(begin);
      begin += k;
    }
    m.next_state.insert(m.next_state.end(), next_state.begin(), next_state.end());
    m.probability.insert(m.probability.end(), probability.begin(), probability.end());
    m.expected_reward.insert(m.expected_reward.end(), expected_reward.begin(),
                             expected_reward.end());
    m.terminal.insert(m.terminal.end(), terminal.begin(), terminal.end());
    valid_rows.insert(valid_rows.end(), valid.begin(), valid.end());
    for (const unsigned char v : valid) any_invalid = any_invalid || v == 0;
  }
};

}  // namespace

CompiledModel compile_model(const TabularModel& model, int threads) {
  CompiledModel m;
  m.num_states = model.num_states();
  m.num_actions = model.num_actions();
  const std::size_t rows = static_cast<std::size_t>(m.num_states) * m.num_actions;
  reserve_huge(m.row_begin, rows + 1);
  // Reserved from the estimate, so that the outcome arrays do not double past what the memory
  // check counted.
  const auto outcomes =
      static_cast<std::size_t>(std::min(1.02 * estimate_compiled_size(model).outcomes, 2.2e9));
  reserve_huge(m.next_state, outcomes);
  reserve_huge(m.probability, outcomes);
  reserve_huge(m.expected_reward, rows);
  m.terminal.reserve(static_cast<std::size_t>(m.num_states));
  bool any_invalid = false;
  std::vector<unsigned char> valid;
  valid.reserve(rows);

  // Runs of states small enough that their buffers stay in cache and add nothing to the peak
  // memory; thread t compiles runs t, t + T, ... and appends each when the one before is in.
  constexpr int kRun = 1024;
  const int runs = (m.num_states + kRun - 1) / kRun;
  const int T = rows >= 65536 ? std::max(1, std::min(threads, runs)) : 1;
  std::mutex mutex;
  std::condition_variable turn;
  int appended = 0;
  bool failed = false;
  parallel_for_threads(T, [&](int t) {
    CompiledRows part;
    std::vector<Transition> out;
    try {
      for (int r = t; r < runs; r += T) {
        part.compile(model, r * kRun, std::min(m.num_states, (r + 1) * kRun), out);
        std::unique_lock lock(mutex);
        turn.wait(lock, [&] { return appended == r || failed; });
        if (failed) return;
        part.append_to(m, valid, any_invalid);
        ++appended;
        turn.notify_all();
      }
    } catch (...) {
      const std::lock_guard lock(mutex);
      failed = true;
      turn.notify_all();
      throw;
    }
  });
  if (any_invalid) m.valid = std::move(valid);
  m.row_begin.push_back(static_cast<int>(m.next_state.size()));
  m.initial = model.initial_distribution();
  return m;
}

CompiledModelSize estimate_compiled_size(const TabularModel& model) {
  CompiledModelSize size;
  const double S = model.num_states(), A = model.num_actions();
  size.rows = S * A;
  constexpr long long kSamples = 4096;
  const long long samples = std::min<long long>(kSamples, static_cast<long long>(size.rows));
  std::vector<Transition> out;
  double total = 0;
  for (long long k = 0; k < samples; ++k) {
    // Evenly spread rows (the k-th of `samples` through the table), whatever their order.
    const auto row = static_cast<long long>((static_cast<double>(k) + 0.5) * size.rows /
                                            static_cast<double>(samples));
    const int s = static_cast<int>(row / model.num_actions());
    const int a = static_cast<int>(row % model.num_actions());
    if (!model.is_terminal(s) && !model.action_valid(s, a)) continue;
    model.transitions(s, a, out);
    total += static_cast<double>(out.size());
  }
  size.outcomes = samples > 0 ? total / static_cast<double>(samples) * size.rows : 0;
  return size;
}

double CompiledModelSize::bytes(int q_copies) const {
  // row_begin, expected_reward and valid per row, next_state and probability per outcome.
  return rows * (sizeof(int) + sizeof(double) + 1 + q_copies * sizeof(double)) +
         outcomes * (sizeof(int) + sizeof(double));
}

namespace {

// Below this many rows a sweep takes less than starting a thread.
constexpr std::size_t kRowsPerThread = 1 << 16;

int threads_for(std::size_t rows, int threads) {
  return static_cast<int>(std::clamp<std::size_t>(rows / kRowsPerThread, 1,
                                                  static_cast<std::size_t>(std::max(threads, 1))));
}

}  // namespace

void state_values(const CompiledModel& m, std::span<const double> q, std::span<double> v,
                  int threads) {
  const auto A = static_cast<std::size_t>(m.num_actions);
  const auto S = static_cast<std::size_t>(m.num_states);
  const int T = threads_for(S * A, threads);
  parallel_for_threads(T, [&](int t) {
    const Share part = share_of(S, t, T);
    for (std::size_t s = part.begin; s < part.end; ++s) {
      if (m.terminal[s]) {
        v[s] = 0.0;
        continue;
      }
      const double* row = q.data() + s * A;
      v[s] = *std::max_element(row, row + A);
    }
  });
}

double bellman_sweep(const CompiledModel& m, double gamma, std::span<const double> q,
                     std::span<double> q_next, std::span<double> v, int threads) {
  state_values(m, q, v, threads);
  const auto S = static_cast<std::size_t>(m.num_states);
  const auto A = static_cast<std::size_t>(m.num_actions);
  const int T = threads_for(S * A, threads);
  std::vector<double> residuals(static_cast<std::size_t>(T), 0.0);
  parallel_for_threads(T, [&](int t) {
    // Whole states per thread: a thread's rows are contiguous.
    const Share part = share_of(S, t, T);
    double residual = 0;
    for (std::size_t r = part.begin * A; r < part.end * A; ++r) {
      if (!m.is_valid(r)) {
        q_next[r] = -std::numeric_limits<double>::infinity();
        continue;
      }
      double value = 0;
      if (!m.terminal[r / A]) {
        double expected_next = 0;
        for (int k = m.row_begin[r]; k < m.row_begin[r + 1]; ++k) {
          expected_next += m.probability[static_cast<std::size_t>(k)] *
                           v[static_cast<std::size_t>(m.next_state[static_cast<std::size_t>(k)])];
        }
        value = m.expected_reward[r] + gamma * expected_next;
      }
      // NaN-propagating (std::max would drop a NaN): a value that overflowed must show.
      if (const double d = std::fabs(value - q[r]); !(d <= residual)) residual = d;
      q_next[r] = value;
    }
    residuals[static_cast<std::size_t>(t)] = residual;
  });
  double residual = 0;
  for (const double d : residuals) {
    if (!(d <= residual)) residual = d;
  }
  return residual;
}

int greedy_action(std::span<const double> q_row) {
  return static_cast<int>(std::max_element(q_row.begin(), q_row.end()) - q_row.begin());
}

}  // namespace marl::rl

namespace marl::rl {

std::vector<double> policy_values(const CompiledModel& m, double gamma, std::span<const int> policy,
                                  double tolerance, int max_sweeps) {
  const auto S = static_cast<std::size_t>(m.num_states);
  std::vector<double> v(S, 0.0), next(S, 0.0);
  for (int sweep = 0; sweep < max_sweeps; ++sweep) {
    double change = 0;
    for (std::size_t s = 0; s < S; ++s) {
      if (m.terminal[s]) continue;
      const std::size_t r = m.row(static_cast<int>(s), policy[s]);
      if (!m.is_valid(r)) {
        throw std::invalid_argument("the policy takes action " + std::to_string(policy[s]) +
                                    ", which the model forbids, in state " + std::to_string(s));
      }
      double expected = 0;
      for (int k = m.row_begin[r]; k < m.row_begin[r + 1]; ++k) {
        expected += m.probability[static_cast<std::size_t>(k)] *
                    v[static_cast<std::size_t>(m.next_state[static_cast<std::size_t>(k)])];
      }
      next[s] = m.expected_reward[r] + gamma * expected;
      if (const double d = std::fabs(next[s] - v[s]); !(d <= change)) change = d;
    }
    v.swap(next);
    if (!(change >= tolerance)) break;  // converged, or NaN: more sweeps cannot help
  }
  return v;
}

}  // namespace marl::rl

namespace marl::rl {

std::string write_tabular_results(RunContext& ctx, const TabularModel& model,
                                  std::span<const int> policy, std::span<const double> values) {
  std::ostringstream table;
  for (const auto& column : model.state_columns()) table << column << ',';
  table << "value,greedy_action\n";
  for (int s = 0; s < model.num_states(); ++s) {
    for (auto c : model.state_coordinates(s)) table << c << ',';
    const int a = policy[static_cast<std::size_t>(s)];
    table << format_real(values[static_cast<std::size_t>(s)]) << ','
          << (a < 0 ? std::string("none") : model.action_name(a)) << '\n';
  }
  ctx.write_artifact("values.csv", table.str());
  const std::string picture = model.render_policy(policy, values);
  ctx.write_artifact("policy.txt", picture);
  return console_picture(picture);
}

std::string console_picture(const std::string& picture) {
  const auto lines = std::count(picture.begin(), picture.end(), '\n');
  if (lines <= kMaxConsolePictureLines && picture.size() <= 100u * kMaxConsolePictureLines) {
    return picture;
  }
  return "(the policy picture has " + std::to_string(lines) + " lines; it is in policy.txt)\n";
}

}  // namespace marl::rl

namespace marl::rl {

std::vector<int> read_tabular_policy(const std::filesystem::path& run_dir,
                                     const TabularModel& model) {
  const std::filesystem::path path = run_dir / "values.csv";
  std::ifstream in(path);
  if (!in) throw InputError({path.string(), 0, 0}, "", "cannot read the run's values.csv");
  std::map<std::string, int> actions;
  for (int a = 0; a < model.num_actions(); ++a) actions[model.action_name(a)] = a;
  std::vector<int> policy;
  std::string line;
  std::getline(in, line);  // header
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    const std::string name = line.substr(line.rfind(',') + 1);
    if (name == "none") {
      policy.push_back(-1);
      continue;
    }
    const auto it = actions.find(name);
    if (it == actions.end()) {
      throw InputError({path.string(), line_number, 1}, "greedy_action",
                       "'" + name + "' is not an action of this domain");
    }
    policy.push_back(it->second);
  }
  if (static_cast<int>(policy.size()) != model.num_states()) {
    throw InputError({path.string(), line_number, 1}, "",
                     "has " + std::to_string(policy.size()) + " states; the model has " +
                         std::to_string(model.num_states()));
  }
  return policy;
}

ReturnStats evaluate_tabular_policy(const TabularModel& model, std::span<const int> policy,
                                    Environment& env, const RngStreams& rngs, int episodes,
                                    double gamma) {
  const JointPolicy greedy = [&](const Environment& e, std::span<int> action) {
    const int a = policy[static_cast<std::size_t>(e.tabular_state())];
    model.joint_action(std::max(a, 0), action);
  };
  Rng rng = rngs.stream("evaluation");
  return evaluate_policy(env, greedy, episodes, gamma, rng);
}

}  // namespace marl::rl
