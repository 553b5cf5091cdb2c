#include "rl/replay.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/memory.hpp"
#include "core/sections.hpp"

namespace marl::rl {

const Fields<ReplayDef>& replay_fields() {
  static const Fields<ReplayDef> fields = [] {
    Fields<ReplayDef> f;
    f.add("capacity", &ReplayDef::capacity, "memory size (FIFO)").in_range(1, 1e8);
    f.add("prioritized", &ReplayDef::prioritized, "proportional prioritized replay on a sum tree");
    f.add("alpha", &ReplayDef::alpha, "priority exponent; 0 is uniform").in_range(0, 10);
    f.add("beta0", &ReplayDef::beta0, "initial importance-sampling exponent, annealed to 1")
        .in_range(0, 1);
    f.add("beta_steps", &ReplayDef::beta_steps, "updates over which beta grows to 1")
        .in_range(0, 1e10);
    f.add("eps", &ReplayDef::eps, "added to |delta| so no transition is never replayed")
        .greater_than(0);
    f.choice("normalize", &ReplayDef::normalize,
             {{"memory", ReplayDef::Normalize::Memory}, {"batch", ReplayDef::Normalize::Batch}},
             "divide the weights by the largest possible over the memory, or in the batch");
    return f;
  }();
  return fields;
}

const ReplayDef& replay_section(const SectionValues& sections, int batch_size, const Params& p) {
  const ReplayDef& replay = sections.get<ReplayDef>("replay");
  if (static_cast<std::size_t>(batch_size) > replay.capacity) {
    p.fail("batch_size", std::to_string(batch_size) + " is more than the replay memory holds (" +
                             "replay.capacity " + std::to_string(replay.capacity) +
                             "): raise the capacity or lower the batch");
  }
  return replay;
}

void require_replay_memory(double bytes, const SectionValues& sections) {
  const auto& entry = sections.entries().at("replay");
  const MemoryBudget& budget = MemoryBudget::current();
  const std::string what = "the replay memory of " +
                           std::to_string(sections.get<ReplayDef>("replay").capacity) +
                           " transitions";
  // A checkpoint holds a copy of the memory while it is written.
  if (budget.checkpoints()) {
    budget.require(
        2 * bytes, what + " and its copy in a checkpoint", entry.where, "replay.capacity",
        "lower replay.capacity, or write no checkpoints (experiment.checkpoint_seconds: 0)");
  } else {
    budget.require(bytes, what, entry.where, "replay.capacity", "lower replay.capacity");
  }
}

void ReplayIndex::save(StateWriter& w) const {
  w.put(static_cast<std::uint64_t>(next_));
  w.put(static_cast<std::uint64_t>(size_));
  w.put(samples_drawn_);
  w.put(max_priority_);
  tree_.save(w);
}

void ReplayIndex::load(StateReader& r) {
  const auto next = r.get<std::uint64_t>();
  const auto size = r.get<std::uint64_t>();
  // A FIFO fills its slots in order: below capacity the next slot is the size.
  if (size > def_.capacity || next >= def_.capacity || (size < def_.capacity && next != size)) {
    r.fail("holds a replay index past its end");
  }
  const auto drawn = r.get<long long>();
  const auto max_priority = r.get<double>();
  if (drawn < 0 || !std::isfinite(max_priority) || !(max_priority > 0)) {
    r.fail("holds an invalid replay schedule");
  }
  tree_.load(r);
  if (def_.prioritized) {
    for (std::size_t i = 0; i < def_.capacity; ++i) {
      if ((i < size) != (tree_.get(i) > 0)) r.fail("holds priorities that do not match its slots");
    }
  }
  next_ = next;
  size_ = size;
  samples_drawn_ = drawn;
  max_priority_ = max_priority;
}

void Replay::save(StateWriter& w) const {
  index_.save(w);
  w.put_vector(observations_);
  w.put_vector(next_observations_);
  w.put_vector(rewards_);
  w.put_vector(actions_);
  w.put_vector(terminals_);
  w.put_vector(steps_);
  w.put_vector(next_masks_);
}

void Replay::load(StateReader& r, int actions) {
  index_.load(r);
  r.get_array(std::span<float>(observations_));
  r.get_array(std::span<float>(next_observations_));
  r.get_array(std::span<float>(rewards_));
  r.get_array(std::span<int>(actions_));
  r.get_array(std::span<std::uint8_t>(terminals_));
  r.get_array(std::span<std::uint8_t>(steps_));
  r.get_array(std::span<std::uint8_t>(next_masks_));
  for (const auto steps : steps_) {
    if (steps < 1 || steps > kMaxSteps) r.fail("holds an invalid n-step count");
  }
  for (const int a : actions_) {
    if (a < 0 || a >= actions) r.fail("holds an action outside this run's actions");
  }
  for (const auto flag : terminals_) {
    if (flag > 1) r.fail("holds an invalid terminal flag");
  }
}

double Replay::bytes(const ReplayDef& def, int observation_size, int mask_size) {
  const double per = 2.0 * observation_size * sizeof(float) + sizeof(float) + sizeof(int) + 2 +
                     static_cast<double>(mask_size);
  return static_cast<double>(def.capacity) * per + SumTree::bytes(def.capacity);
}

namespace {
[[maybe_unused]] const bool registered = SectionRegistry::global().add(
    table_section("replay", "experience replay memory",
                  "replay (for algorithms with a replay memory)", replay_fields()));
}  // namespace

ReplayIndex::ReplayIndex(ReplayDef def) : def_(def), tree_(std::max<std::size_t>(def.capacity, 1)) {
  if (def.capacity == 0) throw std::invalid_argument("replay capacity must be at least 1");
}

std::size_t ReplayIndex::push() {
  const std::size_t slot = next_;
  // A new transition gets the largest priority so far, so it is replayed at least once soon.
  // Uniform replay never reads the tree.
  if (def_.prioritized) tree_.set(slot, max_priority_);
  next_ = (next_ + 1) % def_.capacity;
  size_ = std::min(size_ + 1, def_.capacity);
  return slot;
}

Replay::Replay(ReplayDef def, int observation_size, int mask_size)
    : index_(def),
      stride_(static_cast<std::size_t>(observation_size)),
      observations_(def.capacity * stride_),
      next_observations_(def.capacity * stride_),
      rewards_(def.capacity),
      actions_(def.capacity),
      terminals_(def.capacity),
      steps_(def.capacity, 1),
      mask_size_(static_cast<std::size_t>(mask_size)),
      next_masks_(def.capacity * mask_size_) {}

void Replay::add(std::span<const float> observation, int action, float reward,
                 std::span<const float> next_observation, bool terminal,
                 std::span<const std::uint8_t> next_mask, int steps) {
  if (steps < 1 || steps > kMaxSteps)
    throw std::invalid_argument("Replay::add: steps out of range");
  const std::size_t slot = index_.push();
  if (mask_size_ > 0) {
    std::copy(next_mask.begin(), next_mask.end(), next_masks_.begin() + slot * mask_size_);
  }
  std::copy(observation.begin(), observation.end(), observations_.begin() + slot * stride_);
  std::copy(next_observation.begin(), next_observation.end(),
            next_observations_.begin() + slot * stride_);
  actions_[slot] = action;
  rewards_[slot] = reward;
  terminals_[slot] = terminal ? 1 : 0;
  steps_[slot] = static_cast<std::uint8_t>(steps);
}

double ReplayIndex::beta() const {
  if (def_.beta_steps <= 0) return 1.0;
  const double progress =
      std::min(1.0, static_cast<double>(samples_drawn_) / static_cast<double>(def_.beta_steps));
  return def_.beta0 + (1.0 - def_.beta0) * progress;
}

void ReplayIndex::sample(std::size_t batch, Rng& rng, ReplaySample& out) {
  if (size_ == 0) throw std::logic_error("sampling an empty replay memory");
  out.indices.resize(batch);
  out.weights.assign(batch, 1.0f);
  if (!def_.prioritized) {
    for (auto& i : out.indices) i = static_cast<std::size_t>(rng.below(size_));
    ++samples_drawn_;
    return;
  }
  const double total = tree_.total();
  const double segment = total / static_cast<double>(batch);
  const auto minus_beta = static_cast<float>(-beta());
  // w_i = (N P(i))^-beta divided by the largest weight, which belongs to the smallest priority
  // (over the memory or in the batch): w_i / w_max = (p_i / p_min)^-beta, one single-precision
  // power per sample (the weights are single precision anyway).
  double smallest = std::numeric_limits<double>::infinity();
  out.masses.resize(batch);
  for (std::size_t k = 0; k < batch; ++k) {
    out.masses[k] = segment * (static_cast<double>(k) + rng.uniform());
  }
  for (std::size_t k0 = 0; k0 < batch; k0 += 64) {
    const std::size_t count = std::min<std::size_t>(64, batch - k0);
    tree_.find_many({out.masses.data() + k0, count}, {out.indices.data() + k0, count});
  }
  for (std::size_t k = 0; k < batch; ++k) smallest = std::min(smallest, tree_.get(out.indices[k]));
  if (def_.normalize == ReplayDef::Normalize::Memory) smallest = tree_.min();
  for (std::size_t k = 0; k < batch; ++k) {
    const auto ratio = static_cast<float>(tree_.get(out.indices[k]) / smallest);
    out.weights[k] = std::pow(ratio, minus_beta);
  }
  ++samples_drawn_;
}

void ReplayIndex::update_priorities(std::span<const std::size_t> indices,
                                    std::span<const double> td_errors) {
  if (!def_.prioritized) return;
  const auto alpha = static_cast<float>(def_.alpha);
  for (std::size_t k = 0; k < indices.size(); ++k) {
    // Single precision is ample for a sampling weight and its power is several times cheaper.
    const double p = std::pow(static_cast<float>(std::abs(td_errors[k]) + def_.eps), alpha);
    tree_.set(indices[k], p);
    max_priority_ = std::max(max_priority_, p);
  }
}

}  // namespace marl::rl
