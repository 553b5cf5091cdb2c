// A checkpoint: any bytes are read back by read_checkpoint and by the parts every learner restores
// (random streams, evaluation statistics, the convergence record, the training episode, a network
// with its optimizer, both replay memories with priorities), or are refused (nothing, or an
// InputError); what was accepted is usable: the replay memories sample valid slots and the
// environment steps on. The input is the file without its checksum: the harness appends the right
// one, so that mutations reach the readers behind it (a wrong checksum is refused at once, and a
// test covers that).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/algorithm.hpp"
#include "core/episode_record.hpp"
#include "core/error.hpp"
#include "core/evaluation.hpp"
#include "core/results.hpp"
#include "core/rng.hpp"
#include "envs/grid_map.hpp"
#include "envs/gridworld.hpp"
#include "fuzz_support.hpp"
#include "marl/team_replay.hpp"
#include "nn/optimizer.hpp"
#include "nn/serialization.hpp"
#include "nn/topology.hpp"
#include "rl/convergence.hpp"
#include "rl/replay.hpp"

namespace {

using namespace marl;

constexpr int kActions = 4;  // the grid world's

rl::ReplayDef replay_def() {
  rl::ReplayDef def;
  def.capacity = 16;
  def.prioritized = true;
  return def;
}

const team::TeamLayout kLayout{2, 3, 4, 5, {}, {}};

struct Parts {
  std::shared_ptr<const envs::GridWorldModel> world = std::make_shared<const envs::GridWorldModel>(
      envs::load_grid_map(std::filesystem::path(MARL_SOURCE_DIR) / "configs/maps/4x3.txt"),
      envs::GridWorldDef{});
  envs::GridWorld env{world};
  nn::Network<float> net{nn::parse_network_def("{layers: [{dense: 8, activation: relu}]}"),
                         nn::Shape{3, 1, 1}, kActions};
  nn::Optimizer<float> optimizer{nn::OptimizerDef{}, net.num_params()};
  rl::Replay replay{replay_def(), 3};
  team::TeamReplay team_replay{replay_def(), kLayout};
  Rng env_rng{7};
  EpisodeRecord record;
  ReturnStats stats;
  rl::ConvergenceRecord convergence;
};

// Every part, in the order load() reads them (the seed).
void save(StateWriter& w, Parts& p) {
  w.put(Rng(3));
  p.stats.save(w);
  p.convergence.save(w);
  p.record.save(w, p.env_rng);
  nn::save_state(w, p.net, &p.optimizer);
  p.replay.save(w);
  p.team_replay.save(w);
}

void load(StateReader& r, Parts& p) {
  Rng rng = r.get<Rng>();
  p.stats.load(r);
  p.convergence.load(r);
  p.record.restore(r, p.env, p.env_rng);
  nn::load_state(r, p.net, &p.optimizer);
  p.replay.load(r, kActions);
  p.team_replay.load(r);
  if (!r.at_end()) r.fail("holds more than the parts");
  // What was accepted works: slots sampled from the memories exist, the episode goes on.
  rl::ReplaySample sample;
  for (int k = 0; k < 3; ++k) {
    if (p.replay.size() > 0) {
      p.replay.sample(8, rng, sample);
      for (std::size_t i : sample.indices) {
        if (i >= p.replay.size()) throw std::logic_error("a sampled slot is past the memory");
      }
    }
    if (p.team_replay.size() > 0) {
      p.team_replay.sample(8, rng, sample);
      for (std::size_t i : sample.indices) {
        if (i >= p.team_replay.size()) throw std::logic_error("a sampled team slot is past it");
        for (int a = 0; a < kLayout.agents; ++a) (void)p.team_replay.action(i, a);
      }
    }
  }
  const int action[] = {static_cast<int>(rng.below(kActions))};
  double reward[1];
  p.record.step(p.env, action, reward, p.env_rng);
}

void fill(Parts& p) {
  Rng rng(1);
  p.net.initialize(rng);
  p.record.reset(p.env, p.env_rng);
  double reward[1];
  for (int t = 0; t < 3; ++t) {
    const int action[] = {t % kActions};
    p.record.step(p.env, action, reward, p.env_rng);
  }
  const std::vector<float> obs(3, 0.5f);
  for (int k = 0; k < 10; ++k) p.replay.add(obs, k % kActions, 1.0f, obs, k == 9);
  std::vector<float> o(6, 0.25f), s(4, 0.5f);
  std::vector<int> joint{1, 4};
  std::vector<double> rewards{1.0, -1.0};
  std::vector<std::uint8_t> masks(10, 1);
  for (int k = 0; k < 5; ++k) p.team_replay.add({o, o, s, s, joint, rewards, masks, masks, {}});
  const std::size_t slots[] = {0, 3};
  const double td[] = {0.5, 2.0};
  p.replay.update_priorities(slots, td);
  p.team_replay.update_priorities(slots, td);
  p.stats.episodes = 2;
  p.stats.agent_return_means = {0.5};
  p.convergence.add(100, 0.25);
}

}  // namespace

// With MARL_FUZZ_SEED set, writes a valid input there (a checkpoint of every part, checksum cut)
// and exits: scripts/fuzz.sh makes the seed corpus so.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* out = std::getenv("MARL_FUZZ_SEED")) {
    Parts parts;
    fill(parts);
    const std::filesystem::path dir = std::string(out) + ".run";
    std::filesystem::create_directories(dir);
    const RngStreams rngs(0);
    RunContext ctx(parts.env, rngs, EvaluationSettings{1, 1}, dir, nullptr);
    ctx.begin_curve({CurveWriter::Column{"step", CurveWriter::ColumnKind::Int}});
    const double row[] = {1};
    ctx.log(row);
    ctx.save_checkpoint(1, [&](StateWriter& w) { save(w, parts); });
    std::ifstream in(dir / "checkpoint.bin", std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(out, std::ios::binary) << bytes.substr(0, bytes.size() - 8);
    // The seed must reach every part: read it back as an input would be.
    const std::optional<CheckpointFile> file = read_checkpoint(dir / "checkpoint.bin");
    if (!file) throw std::logic_error("the seed checkpoint is not read back");
    Parts loaded;
    StateReader r(file->restored.learner, file->restored.file);
    load(r, loaded);
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(fuzz::as_text(data, size));
  const std::uint64_t checksum = fnv1a64(bytes);
  bytes.append(reinterpret_cast<const char*>(&checksum), sizeof checksum);
  const auto path =
      fuzz::as_file(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), ".ckpt");
  const std::optional<CheckpointFile> file = read_checkpoint(path);
  if (!file) return 0;
  static Parts parts;  // the grid world and the network are built once
  try {
    StateReader r(file->restored.learner, file->restored.file);
    load(r, parts);
  } catch (const InputError&) {
    // Refused; the next input loads every part again.
  }
  return 0;
}
