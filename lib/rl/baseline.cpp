// Fixed policies as baselines for learners: uniformly random joint actions, or the domain's own
// hand-written heuristic (a scripted patrol, say), evaluated on the same "evaluation" stream as
// the learners' greedy policies, so all see the same episodes' randomness.
#include <sstream>
#include <string>
#include <vector>

#include "core/algorithm.hpp"
#include "core/evaluation.hpp"
#include "core/registry.hpp"

namespace marl::rl {
namespace {

class Baseline final : public Algorithm {
 public:
  Baseline(bool heuristic, double gamma) : heuristic_(heuristic), gamma_(gamma) {}

  void run(RunContext& ctx) override {
    using Col = CurveWriter::Column;
    std::vector<Col> columns = {Col{"episodes", CurveWriter::ColumnKind::Int},
                                Col{"eval_return_mean"}, Col{"eval_return_std"},
                                Col{"eval_discounted_return_mean"}, Col{"eval_steps_mean"}};
    for (const std::string& name : ctx.env().episode_metric_names()) {
      columns.push_back(Col{"eval_" + name});
    }
    ctx.begin_curve(std::move(columns));
    const ReturnStats stats = evaluate(ctx.env(), ctx.rngs(), ctx.evaluation().episodes);
    std::vector<double> row = {static_cast<double>(stats.episodes), stats.return_mean,
                               stats.return_std, stats.discounted_return_mean, stats.steps_mean};
    row.insert(row.end(), stats.metric_means.begin(), stats.metric_means.end());
    ctx.log(row);
    set_evaluation_metrics(ctx, stats);
    ctx.set_metric("policy", std::string(heuristic_ ? "heuristic" : "random"));
    std::ostringstream report;
    report << "baseline (" << (heuristic_ ? "heuristic" : "random") << "): return "
           << stats.return_mean << " +- " << stats.return_std << " over " << stats.episodes
           << " episodes";
    ctx.print(report.str());
  }

  // The policy is its own definition: replaying "the saved policy" is running it again.
  bool can_evaluate_saved() const override { return true; }
  ReturnStats evaluate_saved(const std::filesystem::path&, Environment& env, const RngStreams& rngs,
                             int episodes) override {
    return evaluate(env, rngs, episodes);
  }

 private:
  ReturnStats evaluate(Environment& env, const RngStreams& rngs, int episodes) const {
    Rng choice = rngs.stream("exploration");
    std::vector<int> actions_per_agent;
    for (int i = 0; i < env.num_agents(); ++i) actions_per_agent.push_back(env.num_actions(i));
    const JointPolicy policy = [&](const Environment&, std::span<int> action) {
      if (heuristic_) {
        env.heuristic_action(action);
        return;
      }
      for (std::size_t i = 0; i < action.size(); ++i) {
        action[i] =
            static_cast<int>(choice.below(static_cast<std::uint64_t>(actions_per_agent[i])));
      }
    };
    Rng rng = rngs.stream("evaluation");
    return evaluate_policy(env, policy, episodes, gamma_, rng);
  }

  bool heuristic_;
  double gamma_;
};

struct BaselineDef {
  bool heuristic = false;
  double gamma = 0.99;
};

const Fields<BaselineDef>& baseline_fields() {
  static const Fields<BaselineDef> fields = [] {
    Fields<BaselineDef> f;
    f.choice("policy", &BaselineDef::heuristic, {{"random", false}, {"heuristic", true}},
             "uniformly random joint actions, or the environment's hand-written policy");
    f.add("gamma", &BaselineDef::gamma, "discount of the reported discounted return")
        .in_range(0, 1);
    return f;
  }();
  return fields;
}

std::unique_ptr<Algorithm> build_baseline(const BaselineDef& def, const Params& p,
                                          const AlgorithmContext& context) {
  if (def.heuristic && !context.env.has_heuristic()) {
    p.fail("policy", "this environment has no heuristic policy");
  }
  return std::make_unique<Baseline>(def.heuristic, def.gamma);
}

[[maybe_unused]] const bool registered =
    AlgorithmRegistry::global().add(AlgorithmRegistry::component(
        "baseline", "evaluates a random or the domain's heuristic policy (no learning)",
        baseline_fields(), &build_baseline));

}  // namespace
}  // namespace marl::rl
