#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/environment.hpp"
#include "core/evaluation.hpp"
#include "core/tabular_model.hpp"

namespace marl {
class RunContext;
}  // namespace marl

namespace marl::rl {

/// A TabularModel flattened once into compressed rows, so a Bellman sweep is a tight loop over
/// arrays instead of a virtual call and a vector per (state, action).
struct CompiledModel {
  int num_states = 0;
  int num_actions = 0;
  std::vector<int> row_begin;  ///< (state * num_actions + action) -> first outcome; size S*A + 1
  std::vector<int> next_state;
  std::vector<double> probability;
  std::vector<double> expected_reward;  ///< sum over outcomes of p * r, per (state, action)
  std::vector<unsigned char> terminal;  ///< per state
  /// Per (state, action): 0 for an action the model's mask forbids (a row with no outcomes);
  /// empty when every action is valid everywhere.
  std::vector<unsigned char> valid;
  std::vector<std::pair<int, double>> initial;

  bool is_valid(std::size_t row) const { return valid.empty() || valid[row] != 0; }
  std::size_t row(int state, int action) const {
    return static_cast<std::size_t>(state) * static_cast<std::size_t>(num_actions) +
           static_cast<std::size_t>(action);
  }
};

/// Throws std::logic_error if a row is not a probability distribution (a bug in the model), and
/// std::length_error past 2^31 - 1 outcomes (the width of row_begin). On up to `threads` threads
/// for models of 65,536 rows or more (the model's queries are const, so they may run
/// concurrently); the same bytes for any thread count.
CompiledModel compile_model(const TabularModel& model, int threads = 1);

/// What compile_model would build, estimated before building it from the outcomes of a few
/// thousand (state, action) rows spread over the model.
struct CompiledModelSize {
  double rows = 0;      ///< state-action pairs
  double outcomes = 0;  ///< estimated (next state, probability) entries
  /// Estimated bytes of the compiled model plus `q_copies` Q-value arrays over its rows.
  double bytes(int q_copies) const;
};
CompiledModelSize estimate_compiled_size(const TabularModel& model);

/// V(s) = max_a Q(s, a), 0 for terminal states; on `threads` threads for large models.
void state_values(const CompiledModel& m, std::span<const double> q, std::span<double> v,
                  int threads = 1);

/// One synchronous Bellman optimality backup of every (s, a) (Algorithm 1):
/// q_next(s,a) = sum_s' T(s,a,s') [R(s,a,s') + gamma max_a' q(s',a')], terminal rows 0, rows of
/// invalid actions -infinity (so no maximum picks them).
/// `v` is scratch of size num_states. Returns max |q_next - q|. Rows are split between `threads`
/// threads for large models (each row's value does not depend on the split, so neither does the
/// result).
double bellman_sweep(const CompiledModel& m, double gamma, std::span<const double> q,
                     std::span<double> q_next, std::span<double> v, int threads = 1);

/// The lowest-index action among the maxima of one Q row (ties broken deterministically).
int greedy_action(std::span<const double> q_row);

}  // namespace marl::rl

namespace marl::rl {

/// The exact value of a deterministic policy (policy[s] = action; ignored at terminal states) by
/// iterating its Bellman equation until the change is below `tolerance` (or `max_sweeps`). A
/// policy that takes an action the model forbids is a std::invalid_argument.
std::vector<double> policy_values(const CompiledModel& m, double gamma, std::span<const int> policy,
                                  double tolerance = 1e-10, int max_sweeps = 100000);

}  // namespace marl::rl

namespace marl::rl {

/// The policy picture as the console shows it: whole up to kMaxConsolePictureLines lines, else
/// a line that points to policy.txt (a 5000x5000 map is 263 MB of picture).
std::string console_picture(const std::string& picture);
/// The longest picture printed on the console.
inline constexpr int kMaxConsolePictureLines = 200;

/// values.csv (the state's own columns, then value and greedy_action; "none" at terminal states,
/// where policy[s] is -1) and policy.txt (the model's picture of the policy). Returns the picture
/// for the console (console_picture).
std::string write_tabular_results(RunContext& ctx, const TabularModel& model,
                                  std::span<const int> policy, std::span<const double> values);

}  // namespace marl::rl

namespace marl::rl {

/// The greedy policy a tabular run wrote to run_dir/values.csv, one action per state (-1 at
/// terminal states), and its evaluation on the "evaluation" stream, so that a saved tabular run
/// replays like a saved network. A missing, short or foreign values.csv is an InputError naming
/// the file and line.
std::vector<int> read_tabular_policy(const std::filesystem::path& run_dir,
                                     const TabularModel& model);
ReturnStats evaluate_tabular_policy(const TabularModel& model, std::span<const int> policy,
                                    Environment& env, const RngStreams& rngs, int episodes,
                                    double gamma);

}  // namespace marl::rl
