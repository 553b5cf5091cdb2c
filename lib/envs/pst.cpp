#include "envs/pst.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/registry.hpp"

namespace marl::envs {
namespace {

constexpr int kRetreat = 0, kLoiter = 1, kAdvance = 2;
constexpr const char* kLocationNames[] = {"base", "refuel", "comms", "surveil"};
constexpr const char* kActionNames[] = {"retreat", "loiter", "advance"};

int checked_agents(const PstDef& def) {
  if (def.agents < 1) throw std::invalid_argument("PST needs at least one UAV");
  return def.agents;
}

}  // namespace

PstModel::PstModel(PstDef def)
    : def_(def),
      local_size_(kLocations * (def.full_fuel + 1) * 4),
      space_(std::vector<int>(static_cast<std::size_t>(checked_agents(def)), kActions)),
      index_(*this) {
  if (def_.full_fuel < 1) throw std::invalid_argument("full_fuel must be at least 1");
  if (index_.size() <= 2147483647.0) {
    joint_states_ = static_cast<int>(index_.size());
    joint_actions_ = static_cast<int>(space_.size());
  }
  local_.resize(static_cast<std::size_t>(local_size_ * kActions));
  for (int l = 0; l < local_size_; ++l) {
    const PstUav u = decode_uav(l);
    for (int a = 0; a < kActions; ++a) {
      auto& out = local_[static_cast<std::size_t>(l * kActions + a)];
      const bool moves = a != kLoiter;
      const double noise = moves ? def_.motion_noise : 0.0;
      for (const auto& [executed, p_move] :
           {std::pair{a, 1.0 - noise}, std::pair{kLoiter, noise}}) {
        if (p_move == 0.0) continue;
        PstUav n = u;
        n.location = std::clamp(u.location + executed - 1, 0, kLocations - 1);
        const bool stays = executed == kLoiter;
        const bool free_loiter = stays && (u.location == static_cast<int>(PstLocation::Base) ||
                                           u.location == static_cast<int>(PstLocation::Refuel));
        const int burned = free_loiter || u.fuel == 0 ? 0 : 1;
        n.fuel = u.fuel - burned;
        if (stays && u.location == static_cast<int>(PstLocation::Refuel)) n.fuel = def_.full_fuel;
        const double reward = def_.fuel_burn_reward * burned;
        const double pa = u.actuator ? def_.actuator_failure : 1.0;
        const double ps = u.sensor ? def_.sensor_failure : 1.0;
        for (const bool act_fails : {false, true}) {
          for (const bool sen_fails : {false, true}) {
            const double p = p_move * (act_fails ? pa : 1 - pa) * (sen_fails ? ps : 1 - ps);
            if (p == 0.0) continue;
            PstUav m = n;
            m.actuator = u.actuator && !act_fails;
            m.sensor = u.sensor && !sen_fails;
            if (stays && u.location == static_cast<int>(PstLocation::Base)) {
              m.actuator = m.sensor = true;
            }
            const int next = encode_uav(m);
            auto same = std::find_if(out.begin(), out.end(),
                                     [&](const Transition& t) { return t.next_state == next; });
            if (same == out.end()) {
              out.push_back({next, p, reward});
            } else {
              if (same->reward != reward) {
                throw std::logic_error("PST: one local outcome with two rewards");
              }
              same->probability += p;
            }
          }
        }
      }
    }
  }
}

int PstModel::encode_uav(const PstUav& u) const {
  return u.location + kLocations * (u.fuel + (def_.full_fuel + 1) *
                                                 ((u.actuator ? 1 : 0) + 2 * (u.sensor ? 1 : 0)));
}

PstUav PstModel::decode_uav(int local) const {
  PstUav u;
  u.location = local % kLocations;
  local /= kLocations;
  u.fuel = local % (def_.full_fuel + 1);
  local /= def_.full_fuel + 1;
  u.actuator = (local & 1) != 0;
  u.sensor = (local & 2) != 0;
  return u;
}

bool PstModel::crashed(const PstUav& u) const {
  return u.fuel == 0 && u.location != static_cast<int>(PstLocation::Refuel);
}

bool PstModel::comms_covered(std::span<const int> local) const {
  return std::any_of(local.begin(), local.end(),
                     [](int l) { return l % kLocations == static_cast<int>(PstLocation::Comms); });
}

int PstModel::healthy_at_surveil(std::span<const int> local) const {
  int count = 0;
  for (int l : local) {
    const PstUav u = decode_uav(l);
    if (u.location == static_cast<int>(PstLocation::Surveil) && u.sensor) ++count;
  }
  return count;
}

bool PstModel::local_action_valid(int, int local, int action) const {
  const PstUav u = decode_uav(local);
  const bool at_service = u.location == static_cast<int>(PstLocation::Base) ||
                          u.location == static_cast<int>(PstLocation::Refuel);
  switch (action) {
    case kLoiter:
      return u.fuel == 0 || u.actuator || at_service;
    case kAdvance:
      return u.fuel > 0 && u.actuator && u.location != static_cast<int>(PstLocation::Surveil);
    case kRetreat:
      return u.fuel > 0 && u.location != static_cast<int>(PstLocation::Base);
    default:
      return false;
  }
}

void PstModel::local_transitions(int, int local, int action, std::vector<Transition>& out) const {
  out = local_[static_cast<std::size_t>(local * kActions + action)];
}

double PstModel::state_reward(std::span<const int> local) const {
  if (!comms_covered(local)) return 0.0;
  return def_.surveil_reward * std::min(def_.targets, healthy_at_surveil(local));
}

double PstModel::arrival_reward(std::span<const int> local) const {
  return is_terminal(local) ? def_.crash_reward : 0.0;
}

bool PstModel::is_terminal(std::span<const int> local) const {
  return std::any_of(local.begin(), local.end(), [this](int l) { return crashed(decode_uav(l)); });
}

std::vector<std::pair<std::vector<int>, double>> PstModel::initial_states() const {
  const PstUav start{static_cast<int>(PstLocation::Base), def_.full_fuel, true, true};
  return {{std::vector<int>(static_cast<std::size_t>(def_.agents), encode_uav(start)), 1.0}};
}

void PstModel::transitions(int state, int action, std::vector<Transition>& out) const {
  const auto n = static_cast<std::size_t>(def_.agents);
  std::vector<int> local(n), actions(n);
  index_.decode(static_cast<std::size_t>(state), local);
  space_.decode(action, actions);
  factored_transitions(*this, index_, local, actions, out);
}

bool PstModel::is_terminal(int state) const {
  std::vector<int> local(static_cast<std::size_t>(def_.agents));
  index_.decode(static_cast<std::size_t>(state), local);
  return is_terminal(std::span<const int>(local));
}

bool PstModel::action_valid(int state, int action) const {
  const auto n = static_cast<std::size_t>(def_.agents);
  std::vector<int> local(n), actions(n);
  index_.decode(static_cast<std::size_t>(state), local);
  space_.decode(action, actions);
  for (std::size_t i = 0; i < n; ++i) {
    if (!local_action_valid(static_cast<int>(i), local[i], actions[i])) return false;
  }
  return true;
}

std::vector<std::pair<int, double>> PstModel::initial_distribution() const {
  std::vector<std::pair<int, double>> d;
  for (const auto& [local, p] : initial_states()) {
    d.emplace_back(static_cast<int>(index_.encode(local)), p);
  }
  return d;
}

std::vector<std::string> PstModel::state_columns() const {
  std::vector<std::string> columns;
  for (int i = 0; i < def_.agents; ++i) {
    for (const char* name : {"location", "fuel", "actuator", "sensor"}) {
      columns.push_back(name + std::to_string(i));
    }
  }
  return columns;
}

std::vector<std::int64_t> PstModel::state_coordinates(int state) const {
  std::vector<int> local(static_cast<std::size_t>(def_.agents));
  index_.decode(static_cast<std::size_t>(state), local);
  std::vector<std::int64_t> c;
  for (int l : local) {
    const PstUav u = decode_uav(l);
    c.insert(c.end(), {u.location, u.fuel, u.actuator ? 1 : 0, u.sensor ? 1 : 0});
  }
  return c;
}

std::string PstModel::action_name(int action) const {
  if (action < 0 || action >= joint_actions_) return "none";
  std::vector<int> per(static_cast<std::size_t>(def_.agents));
  space_.decode(action, per);
  std::string name;
  for (std::size_t i = 0; i < per.size(); ++i) {
    if (i) name += '+';
    name += kActionNames[per[i]];
  }
  return name;
}

void PstModel::joint_action(int action, std::span<int> per_agent) const {
  space_.decode(action, per_agent);
}

std::string PstModel::describe(int local) const {
  const PstUav u = decode_uav(local);
  std::string s = kLocationNames[u.location];
  s += " f" + std::to_string(u.fuel);
  s += u.actuator ? " A" : " a";
  s += u.sensor ? "S" : "s";
  return s;
}

std::string PstModel::render_policy(std::span<const int> greedy,
                                    std::span<const double> values) const {
  // The greedy joint policy from the start along the most likely outcome of every step (no
  // failures): the patrol it settles into. A = actuator, S = sensor; lower case when failed.
  const auto n = static_cast<std::size_t>(def_.agents);
  int state = initial_distribution().front().first;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", values[static_cast<std::size_t>(state)]);
  std::string text = "greedy joint policy from the start (value ";
  text += buf;
  text += "), along the most likely outcomes:\n";
  std::vector<int> local(n), per(n);
  std::vector<Transition> out;
  for (int step = 0; step < 3 * (def_.full_fuel + 2); ++step) {
    index_.decode(static_cast<std::size_t>(state), local);
    std::snprintf(buf, sizeof buf, "%3d ", step);
    text += buf;
    for (std::size_t i = 0; i < n; ++i) {
      if (i) text += " | ";
      text += describe(local[i]);
    }
    const int a = greedy[static_cast<std::size_t>(state)];
    if (a < 0) {
      text += "  (terminal)\n";
      break;
    }
    text += "  -> ";
    text += action_name(a);
    text += '\n';
    transitions(state, a, out);
    state = std::max_element(out.begin(), out.end(), [](const Transition& x, const Transition& y) {
              return x.probability < y.probability;
            })->next_state;
  }
  return text;
}

Pst::Pst(std::shared_ptr<const PstModel> model)
    : model_(std::move(model)), local_(static_cast<std::size_t>(model_->num_agents())) {}

void Pst::reset(Rng&) {
  local_ = model_->initial_states().front().first;
  steps_ = 0;
  done_ = false;
}

int Pst::tabular_state() const {
  if (!model_->has_tabular_model()) throw std::logic_error("this PST has no tabular model");
  return static_cast<int>(model_->index().encode(local_));
}

void Pst::set_tabular_state(int state) {
  if (!model_->has_tabular_model() || state < 0 || state >= model_->num_states()) {
    throw std::out_of_range("PST state " + std::to_string(state) + " out of range");
  }
  model_->index().decode(static_cast<std::size_t>(state), local_);
  steps_ = 0;
  done_ = model_->is_terminal(std::span<const int>(local_));
}

StepStatus Pst::step(std::span<const int> joint_action, std::span<double> rewards, Rng& rng) {
  if (done_) throw std::logic_error("PST::step called on a finished episode; call reset()");
  const std::size_t n = local_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const int a = joint_action[i];
    if (a < 0 || a >= PstModel::kActions) throw std::out_of_range("PST action out of range");
    if (!model_->local_action_valid(static_cast<int>(i), local_[i], a)) {
      throw std::invalid_argument("PST: UAV " + std::to_string(i) + " may not " + kActionNames[a] +
                                  " in state " + model_->describe(local_[i]));
    }
  }
  const double shared = model_->state_reward(local_);
  for (std::size_t i = 0; i < n; ++i) {
    model_->local_transitions(static_cast<int>(i), local_[i], joint_action[i], scratch_);
    probabilities_.resize(scratch_.size());
    for (std::size_t k = 0; k < scratch_.size(); ++k) probabilities_[k] = scratch_[k].probability;
    const Transition& t = scratch_[static_cast<std::size_t>(rng.categorical(probabilities_))];
    local_[i] = t.next_state;
    rewards[i] = t.reward;
  }
  const double team = shared + model_->arrival_reward(local_);
  for (std::size_t i = 0; i < n; ++i) rewards[i] += team / static_cast<double>(n);
  ++steps_;
  StepStatus status;
  status.terminated = model_->is_terminal(std::span<const int>(local_));
  status.truncated = !status.terminated && steps_ >= model_->def().max_steps;
  done_ = status.terminated || status.truncated;
  return status;
}

void Pst::write_uav(int agent, std::span<float> out) const {
  const PstUav u = uav(agent);
  for (int k = 0; k < PstModel::kLocations; ++k)
    out[static_cast<std::size_t>(k)] = k == u.location ? 1.0f : 0.0f;
  out[4] = static_cast<float>(u.fuel) / static_cast<float>(model_->def().full_fuel);
  out[5] = u.actuator ? 1.0f : 0.0f;
  out[6] = u.sensor ? 1.0f : 0.0f;
}

void Pst::observe(int agent, std::span<float> out) const {
  write_uav(agent, out);
  out[7] = model_->comms_covered(local_) ? 1.0f : 0.0f;
}

void Pst::state(std::span<float> out) const {
  for (int i = 0; i < num_agents(); ++i) {
    write_uav(i, out.subspan(static_cast<std::size_t>(i * kPerUav), kPerUav));
  }
}

void Pst::action_mask(int agent, std::span<std::uint8_t> mask) const {
  for (int a = 0; a < PstModel::kActions; ++a) {
    mask[static_cast<std::size_t>(a)] =
        model_->local_action_valid(agent, local_[static_cast<std::size_t>(agent)], a) ? 1 : 0;
  }
}

namespace {

const Fields<PstDef>& pst_fields() {
  static const Fields<PstDef> fields = [] {
    Fields<PstDef> f;
    f.add("agents", &PstDef::agents, "number of UAVs").in_range(1, 16);
    f.add("targets", &PstDef::targets, "surveillance pays for at most this many UAVs")
        .in_range(0, 16);
    f.add("full_fuel", &PstDef::full_fuel, "fuel units after refuelling and at the start")
        .in_range(1, 100);
    f.add("actuator_failure", &PstDef::actuator_failure,
          "probability that a UAV's actuator fails on a step")
        .in_range(0, 1);
    f.add("sensor_failure", &PstDef::sensor_failure,
          "probability that a UAV's sensor fails on a step")
        .in_range(0, 1);
    f.add("motion_noise", &PstDef::motion_noise,
          "probability that an advance or retreat becomes a loiter")
        .in_range(0, 1);
    f.add("surveil_reward", &PstDef::surveil_reward,
          "per UAV at surveil with a working sensor (up to targets) while comms is covered");
    f.add("fuel_burn_reward", &PstDef::fuel_burn_reward, "per unit of fuel burned");
    f.add("crash_reward", &PstDef::crash_reward,
          "when a UAV runs out of fuel away from refuel (ends the episode)");
    f.add("max_steps", &PstDef::max_steps, "episode step cap; the episode is truncated there")
        .in_range(1, 1e9);
    return f;
  }();
  return fields;
}

std::unique_ptr<Environment> build_pst(const PstDef& def, const Params&) {
  return std::make_unique<Pst>(std::make_shared<const PstModel>(def));
}

[[maybe_unused]] const bool registered = EnvironmentRegistry::global().add(
    EnvironmentRegistry::component("pst",
                                   "persistent search and track: n UAVs keep a target under "
                                   "surveillance over a comms relay, with fuel and failures",
                                   pst_fields(), &build_pst)
        .with_traits({{traits::kTabularModel, "while its joint states fit a 32-bit index"},
                      {traits::kFactoredModel, ""},
                      {traits::kForbidsMaskedActions, ""}}));

}  // namespace
}  // namespace marl::envs
