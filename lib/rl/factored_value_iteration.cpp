#include "rl/factored_value_iteration.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

#include "core/error.hpp"
#include "core/evaluation.hpp"
#include "core/memory.hpp"
#include "core/parallel.hpp"
#include "core/registry.hpp"
#include "rl/tabular.hpp"

namespace marl::rl {
namespace {

// The per-state caches cost 17 bytes a state; past this they are recomputed on the fly.
constexpr double kMaxCachedStates = 1e8;
// Policy arrays (4 bytes a state) are kept up to this many states.
constexpr double kMaxPolicyStates = 1e8;
// values.csv lists every state up to this many.
constexpr double kMaxListedStates = 1e6;

}  // namespace

FactoredBellman::FactoredBellman(const FactoredModel& model, double gamma, int threads)
    : model_(model), index_(model), gamma_(gamma) {
  if (!(gamma > 0 && gamma < 1)) {
    throw std::invalid_argument("factored value iteration needs 0 < gamma < 1");
  }
  if (index_.size() > 1e12) throw std::invalid_argument("more than 10^12 joint states");
  states_ = static_cast<std::size_t>(index_.size());
  const int n = model.num_agents();
  stride_.push_back(1);
  action_stride_.push_back(1);
  std::vector<Transition> out;
  for (int i = 0; i < n; ++i) {
    Agent ag;
    ag.size = model.local_states(i);
    for (int l = 0; l < ag.size; ++l) {
      ag.first.push_back(static_cast<int>(ag.pairs.size()));
      for (int a = 0; a < model.local_actions(i); ++a) {
        if (!model.local_action_valid(i, l, a)) continue;
        model.local_transitions(i, l, a, out);
        Pair p{l, a, static_cast<int>(ag.next.size()), 0, 0.0};
        double total = 0;
        for (const Transition& t : out) {
          if (t.next_state < 0 || t.next_state >= ag.size || !(t.probability >= 0)) {
            throw std::logic_error("invalid local transition of agent " + std::to_string(i));
          }
          ag.next.push_back(t.next_state);
          ag.prob.push_back(t.probability);
          p.reward += t.probability * t.reward;
          total += t.probability;
        }
        if (std::fabs(total - 1) > 1e-9) {
          throw std::logic_error("local transitions of agent " + std::to_string(i) +
                                 " do not sum to 1");
        }
        p.end = static_cast<int>(ag.next.size());
        ag.pairs.push_back(p);
      }
    }
    ag.first.push_back(static_cast<int>(ag.pairs.size()));
    stride_.push_back(stride_.back() * static_cast<std::size_t>(ag.size));
    action_stride_.push_back(action_stride_.back() * model.local_actions(i));
    agents_.push_back(std::move(ag));
  }
  threads_ = std::min(resolve_threads(threads), agents_.back().size);
  if (static_cast<double>(states_) <= kMaxCachedStates) {
    terminal_.resize(states_);
    state_reward_.resize(states_);
    arrival_.resize(states_);
    std::vector<int> local(static_cast<std::size_t>(n));
    for (std::size_t s = 0; s < states_; ++s) {
      index_.decode(s, local);
      terminal_[s] = model.is_terminal(local) ? 1 : 0;
      state_reward_[s] = model.state_reward(local);
      arrival_[s] = model.arrival_reward(local);
    }
  }
}

std::size_t FactoredBellman::bytes() const {
  std::size_t b = terminal_.size() + (state_reward_.size() + arrival_.size()) * sizeof(double);
  for (const Agent& a : agents_) {
    b += a.pairs.size() * sizeof(Pair) + a.next.size() * (sizeof(int) + sizeof(double));
  }
  return b;
}

FactoredBellman::Fixed FactoredBellman::fixed(std::size_t s, std::vector<int>& local) const {
  if (!terminal_.empty()) return {terminal_[s] != 0, state_reward_[s], arrival_[s]};
  index_.decode(s, local);
  return {model_.is_terminal(local), model_.state_reward(local), model_.arrival_reward(local)};
}

void FactoredBellman::arrival_values(std::span<double> v) const {
  const Agent& top = agents_.back();
  const std::size_t slab = stride_[agents_.size() - 1];
  parallel_for_threads(threads_, [&](int t) {
    const std::size_t lo = static_cast<std::size_t>(top.size) * t / threads_;
    const std::size_t hi = static_cast<std::size_t>(top.size) * (t + 1) / threads_;
    std::vector<int> local(agents_.size());
    for (std::size_t s = lo * slab; s < hi * slab; ++s) {
      const Fixed f = fixed(s, local);
      v[s] = f.arrival + (f.terminal ? 0.0 : gamma_ * v[s]);
    }
  });
}

void FactoredBellman::descend(int level, const Pair* first, const Pair* last, const double* in,
                              double reward, std::size_t state_off, long long action_off,
                              std::vector<std::vector<double>>& buffers, double* v_next,
                              int* greedy) const {
  const auto lu = static_cast<std::size_t>(level);
  const Agent& ag = agents_[lu];
  const auto next = [&](int k) {
    return static_cast<std::size_t>(ag.next[static_cast<std::size_t>(k)]);
  };
  const auto prob = [&](int k) { return ag.prob[static_cast<std::size_t>(k)]; };
  if (level == 0) {
    for (const Pair* p = first; p != last; ++p) {
      double e = 0;
      for (int k = p->begin; k < p->end; ++k) e += prob(k) * in[next(k)];
      const double q = reward + p->reward + e;
      const std::size_t s = state_off + static_cast<std::size_t>(p->local);
      const int joint = static_cast<int>(action_off + p->action);
      if (q > v_next[s] || (greedy && q == v_next[s] && joint < greedy[s])) {
        v_next[s] = q;
        if (greedy) greedy[s] = joint;
      }
    }
    return;
  }
  const std::size_t width = stride_[lu];
  double* buf = buffers[lu].data();
  const Agent& below = agents_[lu - 1];
  for (const Pair* p = first; p != last; ++p) {
    // buf(l'_0..l'_{level-1}) = sum_{l'} T(l' | l, a) in(l'_0..l'_{level-1}, l')
    const double* src = in + width * next(p->begin);
    const double p0 = prob(p->begin);
    for (std::size_t x = 0; x < width; ++x) buf[x] = p0 * src[x];
    for (int k = p->begin + 1; k < p->end; ++k) {
      const double pk = prob(k);
      const double* sk = in + width * next(k);
      for (std::size_t x = 0; x < width; ++x) buf[x] += pk * sk[x];
    }
    descend(level - 1, below.pairs.data(), below.pairs.data() + below.pairs.size(), buf,
            reward + p->reward, state_off + width * static_cast<std::size_t>(p->local),
            action_off + p->action * action_stride_[lu], buffers, v_next, greedy);
  }
}

double FactoredBellman::backup(std::span<const double> u, std::span<double> v_next,
                               std::span<int> greedy) const {
  const int m = static_cast<int>(agents_.size()) - 1;
  const Agent& top = agents_.back();
  const std::size_t slab = stride_[static_cast<std::size_t>(m)];
  std::vector<double> residuals(static_cast<std::size_t>(threads_), 0.0);
  const bool with_greedy = !greedy.empty();
  parallel_for_threads(threads_, [&](int t) {
    const int lo = static_cast<int>(static_cast<long long>(top.size) * t / threads_);
    const int hi = static_cast<int>(static_cast<long long>(top.size) * (t + 1) / threads_);
    const std::size_t s0 = slab * static_cast<std::size_t>(lo),
                      s1 = slab * static_cast<std::size_t>(hi);
    std::fill(v_next.begin() + static_cast<std::ptrdiff_t>(s0),
              v_next.begin() + static_cast<std::ptrdiff_t>(s1),
              -std::numeric_limits<double>::infinity());
    if (with_greedy) {
      std::fill(greedy.begin() + static_cast<std::ptrdiff_t>(s0),
                greedy.begin() + static_cast<std::ptrdiff_t>(s1), std::numeric_limits<int>::max());
    }
    std::vector<std::vector<double>> buffers(agents_.size());
    for (std::size_t i = 1; i < agents_.size(); ++i) buffers[i].resize(stride_[i]);
    // The top agent's pairs of this thread's local states.
    double* out = v_next.data();
    int* g = with_greedy ? greedy.data() : nullptr;
    descend(m, top.pairs.data() + top.first[static_cast<std::size_t>(lo)],
            top.pairs.data() + top.first[static_cast<std::size_t>(hi)], u.data(), 0.0, 0, 0,
            buffers, out, g);
    const double* in = u.data();
    // Add the state's own reward; terminal states are worth nothing.
    std::vector<int> local(agents_.size());
    double residual = 0;
    for (std::size_t s = s0; s < s1; ++s) {
      const Fixed f = fixed(s, local);
      if (f.terminal) {
        out[s] = 0;
        if (g) g[s] = -1;
        continue;
      }
      if (out[s] == -std::numeric_limits<double>::infinity()) {
        throw std::logic_error("state " + std::to_string(s) +
                               " is not terminal but has no valid joint action");
      }
      out[s] += f.state_reward;
      // NaN-propagating, so that values that overflowed stop the solver as diverged.
      const double d = std::fabs(out[s] - (in[s] - f.arrival) / gamma_);
      if (!(d <= residual)) residual = d;
    }
    residuals[static_cast<std::size_t>(t)] = residual;
  });
  double residual = 0;
  for (double r : residuals) {
    if (!(r <= residual)) residual = r;
  }
  return residual;
}

double factored_solve_bytes(double states, bool keep_greedy) {
  return states * (2 * sizeof(double) + (keep_greedy ? sizeof(int) : 0.0) +
                   (states <= kMaxCachedStates ? 17.0 : 0.0));
}

FactoredSolution solve_factored(const FactoredModel& model, const FactoredValueIterationDef& def,
                                bool keep_greedy,
                                const std::function<void(const FactoredSolution&)>& each_sweep,
                                FactoredSolution from) {
  const FactoredBellman bellman(model, def.gamma, def.threads);
  const FactoredIndex index(model);
  FactoredSolution sol = std::move(from);
  const std::size_t S = bellman.num_states();
  if (sol.values.empty()) {
    sol = FactoredSolution{};
    sol.values.assign(S, 0.0);
  } else if (sol.values.size() != S) {
    throw std::invalid_argument("solve_factored: the values to continue from have " +
                                std::to_string(sol.values.size()) + " states, the model " +
                                std::to_string(S));
  }
  std::vector<double> next(S);
  if (keep_greedy) sol.greedy.resize(S);
  const auto starts = model.initial_states();
  while (sol.sweeps < def.max_iterations && !sol.converged) {
    bellman.arrival_values(sol.values);
    sol.residual = bellman.backup(sol.values, next, sol.greedy);
    sol.values.swap(next);
    ++sol.sweeps;
    sol.converged = sol.residual < def.eta;
    sol.start_value = 0;
    for (const auto& [local, p] : starts) sol.start_value += p * sol.values[index.encode(local)];
    if (each_sweep) each_sweep(sol);
  }
  return sol;
}

FactoredValueIteration::FactoredValueIteration(const FactoredModel& model,
                                               FactoredValueIterationDef def)
    : model_(model), def_(def) {}

void FactoredValueIteration::run(RunContext& ctx) {
  const FactoredIndex index(model_);
  const bool policy = index.size() <= kMaxPolicyStates;
  using Col = CurveWriter::Column;
  using K = CurveWriter::ColumnKind;
  ctx.begin_curve({Col{"iteration", K::Int}, Col{"bellman_residual"}, Col{"q_start"}});
  // A checkpoint holds the values after a sweep: the next sweep depends on nothing else.
  FactoredSolution from;
  const auto state_of_run = [&](StateArchive& a, FactoredSolution& s) {
    a.counter(s.sweeps, 1, def_.max_iterations - 1, "sweep");
    a.values(s.residual, s.start_value);
    a.vector(s.values);
    a.require(s.values.size() == static_cast<std::size_t>(index.size()),
              "holds values of " + std::to_string(s.values.size()) + " states where this run has " +
                  std::to_string(static_cast<std::size_t>(index.size())));
    a.finish("factored_value_iteration");
  };
  if (const RestoredCheckpoint* restored = ctx.restored()) {
    StateReader r(restored->learner, restored->file);
    StateArchive a(r);
    state_of_run(a, from);
  }
  const int first_sweep = from.sweeps;
  const auto start = std::chrono::steady_clock::now();
  FactoredValueIterationDef def = def_;
  def.threads = ctx.threads();
  const FactoredSolution sol = solve_factored(
      model_, def, policy,
      [&](const FactoredSolution& s) {
        const double row[] = {static_cast<double>(s.sweeps), s.residual, s.start_value};
        ctx.log(row);
        require_finite(s.residual, "iteration", s.sweeps, "the Bellman residual");
        require_finite(s.start_value, "iteration", s.sweeps, "the value of the start state");
        ctx.progress(s.sweeps, def_.max_iterations, s.start_value);
        if (!s.converged && s.sweeps < def_.max_iterations && ctx.checkpoint_due(s.sweeps)) {
          ctx.save_checkpoint(s.sweeps, [&](StateWriter& w) {
            StateArchive a(w);
            // Saving only reads the solution.
            state_of_run(a, const_cast<FactoredSolution&>(s));
          });
        }
      },
      std::move(from));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::ostringstream report;
  report << "factored_value_iteration: " << (sol.converged ? "converged" : "NOT converged")
         << " after " << sol.sweeps << " sweeps over " << static_cast<double>(index.size())
         << " joint states (residual " << sol.residual << (sol.converged ? " < " : " >= ") << "eta "
         << def_.eta << ")\nvalue of the start state " << sol.start_value << '\n';
  const TabularModel* tabular = ctx.env().tabular_model();
  if (tabular && policy) {
    const JointPolicy greedy = [&](const Environment& env, std::span<int> action) {
      tabular->joint_action(sol.greedy[static_cast<std::size_t>(env.tabular_state())], action);
    };
    Rng rng = ctx.rngs().stream("evaluation");
    const ReturnStats eval =
        evaluate_policy(ctx.env(), greedy, ctx.evaluation().episodes, def_.gamma, rng);
    set_evaluation_metrics(ctx, eval);
    report << "greedy policy return " << eval.return_mean << " +- " << eval.return_std
           << " (std) over " << eval.episodes << " episodes\n";
    if (index.size() <= kMaxListedStates) {
      report << write_tabular_results(ctx, *tabular, sol.greedy, sol.values);
    } else {
      const std::string picture = tabular->render_policy(sol.greedy, sol.values);
      ctx.write_artifact("policy.txt", picture);
      report << "(values.csv is written up to " << kMaxListedStates << " states)\n"
             << console_picture(picture);
    }
  }
  ctx.set_metric("converged", sol.converged);
  ctx.set_metric("iterations", static_cast<std::int64_t>(sol.sweeps));
  ctx.set_metric("bellman_residual", sol.residual);
  ctx.set_metric("eta", def_.eta);
  ctx.set_metric("q_start", sol.start_value);
  ctx.set_metric("num_states", static_cast<double>(index.size()));
  ctx.set_metric("seconds_per_sweep", seconds / std::max(1, sol.sweeps - first_sweep));
  ctx.set_metric("peak_memory_bytes", static_cast<double>(peak_resident_bytes()));
  ctx.print(report.str());
}

namespace {

const Fields<FactoredValueIterationDef>& factored_fields() {
  static const Fields<FactoredValueIterationDef> fields = [] {
    Fields<FactoredValueIterationDef> f;
    f.add("gamma", &FactoredValueIterationDef::gamma, "discount factor (0 < gamma < 1)")
        .in_range(0, 1);
    f.add("eta", &FactoredValueIterationDef::eta, "stop when max |V_{l+1} - V_l| < eta")
        .greater_than(0);
    f.add("max_iterations", &FactoredValueIterationDef::max_iterations,
          "sweep cap; stopping here is reported as not converged")
        .in_range(1, 1e9);
    f.check([](const FactoredValueIterationDef& d, const Params& p) {
      if (d.gamma <= 0 || d.gamma >= 1) p.fail("gamma", "must be strictly between 0 and 1");
    });
    return f;
  }();
  return fields;
}

std::unique_ptr<Algorithm> build_factored(const FactoredValueIterationDef& def, const Params& p,
                                          const AlgorithmContext& context) {
  const FactoredModel* model = context.env.factored_model();
  if (!model) {
    throw InputError(p.section_where(), p.section() + ".type",
                     "factored_value_iteration needs an environment with a factored model "
                     "(per-agent transitions), such as pst");
  }
  // Two value vectors of doubles (plus a policy and caches while those are kept): refuse what
  // cannot fit rather than be killed for memory halfway through.
  const double states = FactoredIndex(*model).size();
  const double need = factored_solve_bytes(states, states <= kMaxPolicyStates);
  std::ostringstream what;
  what << "factored value iteration's value vectors (" << states << " joint states)";
  MemoryBudget::current().require(need, what.str(), p.section_where(), p.section() + ".type",
                                  "use fewer agents");
  return std::make_unique<FactoredValueIteration>(*model, def);
}

[[maybe_unused]] const bool registered = AlgorithmRegistry::global().add(
    AlgorithmRegistry::component(
        "factored_value_iteration",
        "exact value iteration on a factored multi-agent model, no transition rows stored",
        factored_fields(), &build_factored)
        .needing({traits::kFactoredModel}));

}  // namespace
}  // namespace marl::rl
