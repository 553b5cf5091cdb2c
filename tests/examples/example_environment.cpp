// docs/design.md, "How to add an environment": a complete environment in one file. It is
// compiled into the tests and checked there (tests/examples/test_examples.cpp).
#include "core/environment.hpp"
#include "core/registry.hpp"

namespace marl::examples {
namespace {

// The definition: what the config sets. Defaults live here and nowhere else.
struct CoinGameDef {
  int length = 20;  // steps per episode
  double reward = 1.0;
};

// One agent sees a fair coin and is paid `reward` for calling it; the coin is then flipped.
class CoinGame final : public Environment {
 public:
  explicit CoinGame(CoinGameDef def) : def_(def) {}

  int num_agents() const override { return 1; }
  int num_actions(int) const override { return 2; }
  std::vector<int> observation_shape(int) const override { return {1}; }
  std::vector<int> state_shape() const override { return {1}; }
  void reset(Rng& rng) override {
    coin_ = rng.bernoulli(0.5) ? 1 : 0;
    steps_ = 0;
  }
  StepStatus step(std::span<const int> action, std::span<double> rewards, Rng& rng) override {
    rewards[0] = action[0] == coin_ ? def_.reward : 0.0;
    coin_ = rng.bernoulli(0.5) ? 1 : 0;
    return {false, ++steps_ >= def_.length};
  }
  // Every environment bounds its episodes: here the cap at which step() truncates.
  int step_limit() const override { return def_.length; }
  void observe(int, std::span<float> out) const override { out[0] = static_cast<float>(coin_); }
  void state(std::span<float> out) const override { observe(0, out); }
  bool has_heuristic() const override { return true; }
  void heuristic_action(std::span<int> action) override { action[0] = coin_; }

 private:
  CoinGameDef def_;
  int coin_ = 0, steps_ = 0;
};

// The key table: each key bound to its member, with its doc and range.
const Fields<CoinGameDef>& coin_game_fields() {
  static const Fields<CoinGameDef> fields = [] {
    Fields<CoinGameDef> f;
    f.add("length", &CoinGameDef::length, "steps per episode").in_range(1, 1e6);
    f.add("reward", &CoinGameDef::reward, "paid for calling the coin").greater_than(0);
    return f;
  }();
  return fields;
}

// The one registration: `environment: {type: example_coin_game, length: 10}`.
[[maybe_unused]] const bool registered = EnvironmentRegistry::global().add(
    EnvironmentRegistry::component(
        "example_coin_game", "call a fair coin (the how-to example)", coin_game_fields(),
        [](const CoinGameDef& def, const Params&) -> std::unique_ptr<Environment> {
          return std::make_unique<CoinGame>(def);
        })
        .with_traits({{traits::kHeuristicPolicy, ""}}));

}  // namespace
}  // namespace marl::examples
