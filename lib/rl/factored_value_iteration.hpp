#pragma once

#include <functional>
#include <span>
#include <vector>

#include "core/algorithm.hpp"
#include "core/factored_model.hpp"

namespace marl::rl {

/// Exact Bellman optimality backups on a FactoredModel without a joint transition row anywhere.
/// For a joint action, E[U(s')] = sum_{l'_0} T_0 ... sum_{l'_{n-1}} T_{n-1} U(l'_0, ..., l'_{n-1});
/// the sums are taken one agent at a time, slowest agent first, depth first over that agent's
/// valid (local state, action) pairs: each level contracts one agent's next state into a buffer
/// of prod_{j<i} L_j entries that every pair of the agents below reuses. A sweep then costs
/// sum_i (prod_{j>=i} K_j) (prod_{j<i} L_j) o_i multiply-adds (K_j valid pairs, o_i outcomes per
/// pair) and needs the value vectors only: no Q table, no transition rows.
///
/// Threads split the slowest agent's local states, so each writes its own part of the result,
/// in a fixed order: values and greedy actions do not depend on the thread count.
class FactoredBellman {
 public:
  /// threads = 0: one per core.
  FactoredBellman(const FactoredModel& model, double gamma, int threads);

  std::size_t num_states() const { return states_; }
  int threads() const { return threads_; }
  /// Bytes this object holds (the per-state caches of terminal flags and rewards, when kept).
  std::size_t bytes() const;

  /// In place: V(s) becomes U(s) = arrival_reward(s) + [s not terminal] gamma V(s), the value of
  /// arriving in s.
  void arrival_values(std::span<double> v) const;
  /// V'(s) = state_reward(s) + max over valid joint a of [sum_i rbar_i(l_i, a_i) + E U(s')], 0 at
  /// terminal states; greedy (when not empty) gets the maximizing joint action (the lowest index
  /// among ties), -1 at terminal states. Returns max |V'(s) - V(s)| over non-terminal s, where V
  /// is recovered from `u` (so `u` may be the caller's V vector made into U in place).
  double backup(std::span<const double> u, std::span<double> v_next, std::span<int> greedy) const;

 private:
  struct Pair {
    int local, action;
    int begin, end;  ///< outcomes in next_/prob_
    double reward;   ///< expected own reward
  };
  struct Agent {
    int size;
    std::vector<Pair> pairs;  ///< valid pairs, by local state then action
    std::vector<int> first;   ///< local state -> its first pair (size + 1 entries)
    std::vector<int> next;
    std::vector<double> prob;
  };
  struct Fixed {
    bool terminal;
    double state_reward, arrival;
  };
  Fixed fixed(std::size_t s, std::vector<int>& local) const;
  /// One agent's level of the contraction over its pairs [first, last) (all of them below the
  /// top level, one thread's share at the top).
  void descend(int level, const Pair* first, const Pair* last, const double* in, double reward,
               std::size_t state_off, long long action_off,
               std::vector<std::vector<double>>& buffers, double* v_next, int* greedy) const;

  const FactoredModel& model_;
  FactoredIndex index_;
  double gamma_;
  int threads_;
  std::size_t states_;
  std::vector<Agent> agents_;
  std::vector<std::size_t> stride_;  ///< prod_{j<i} L_j
  std::vector<long long> action_stride_;
  std::vector<unsigned char> terminal_;  ///< caches, when the state count allows
  std::vector<double> state_reward_, arrival_;
};

struct FactoredValueIterationDef {
  double gamma = 0.9;
  double eta = 1e-10;  ///< stop when max |V_{l+1} - V_l| < eta
  int max_iterations = 10000;
  int threads = 0;  ///< 0: one per core; results do not depend on it
};

/// The solution of FactoredValueIteration: V* and the greedy joint policy over every joint state.
struct FactoredSolution {
  std::vector<double> values;
  std::vector<int> greedy;
  int sweeps = 0;
  double residual = 0;
  bool converged = false;
  double start_value = 0;  ///< sum_s0 p(s0) V*(s0)
};

/// Value iteration by FactoredBellman until the residual is below eta. `each_sweep`, when given,
/// sees the solution after every sweep. `from`, when it holds values (a resumed run), continues
/// from its sweep; the greedy policy is recomputed by every sweep, so it needs none.
FactoredSolution solve_factored(const FactoredModel& model, const FactoredValueIterationDef& def,
                                bool keep_greedy,
                                const std::function<void(const FactoredSolution&)>& each_sweep = {},
                                FactoredSolution from = {});

/// The bytes solve_factored allocates over `states` joint states: two value vectors, the greedy
/// policy when it is kept, and the caches of small models.
double factored_solve_bytes(double states, bool keep_greedy);

/// value iteration over a FactoredModel (registered as factored_value_iteration): logs one
/// curve row per sweep, then values.csv (while the states are few enough to list) and policy.txt.
class FactoredValueIteration final : public Algorithm {
 public:
  FactoredValueIteration(const FactoredModel& model, FactoredValueIterationDef def);
  void run(RunContext& ctx) override;
  bool resumable() const override { return true; }

 private:
  const FactoredModel& model_;
  FactoredValueIterationDef def_;
};

}  // namespace marl::rl
