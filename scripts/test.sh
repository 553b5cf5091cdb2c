#!/usr/bin/env bash
# Installs what is missing, checks formatting, builds the API reference (failing on undocumented
# public interfaces of lib/core), builds and runs the whole test suite twice: a
# Release build for this machine (with the benchmarks, which also get a short smoke run, and the
# peer comparison's smoke run) and a portable AddressSanitizer + UndefinedBehaviorSanitizer build
# with clang, whose libFuzzer targets then fuzz the input loaders for a few seconds each.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/setup-deps.sh --test
jobs=$(nproc)

echo "== clang-format"
mapfile -t sources < <(git ls-files '*.cpp' '*.hpp')
clang-format --dry-run --Werror "${sources[@]}"

echo "== API reference (doxygen; every public interface of lib/core documented)"
scripts/api-docs.sh build/api

echo "== Release build and tests"
cmake -S . -B build/test -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DMARL_BUILD_TESTS=ON -DMARL_BUILD_BENCH=ON -DMARL_SANITIZE=OFF > /dev/null
# marl-run alone first, as the quickstart builds it: what it needs at run time must come with it.
cmake --build build/test -j "$jobs" --target marl-run
tests/apps/test_quickstart_build.sh build/test
cmake --build build/test -j "$jobs"
ctest --test-dir build/test --output-on-failure -j "$jobs"

echo "== Script tests (plot, sweep with local and Slurm backends, regress)"
MARL_RUN=build/test/marl-run /usr/bin/python3 -m unittest discover -s tests/python -v

echo "== Convergence regression"
MARL_RUN=build/test/marl-run /usr/bin/python3 scripts/regress.py

echo "== Benchmark smoke run"
for b in build/test/bench/bench_*; do
  "$b" --benchmark_min_time=0.01 > /dev/null
done

echo "== AddressSanitizer + UBSan build (clang, portable x86-64, with the libFuzzer targets) and tests"
# Portable (MARL_ARCH=x86-64), so the build packagers make is tested too, golden hashes included;
# the Release build above is the one for this machine that users get.
CXX=clang++-14 CC=clang-14 cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=Debug \
  -DMARL_BUILD_TESTS=ON -DMARL_BUILD_BENCH=OFF -DMARL_SANITIZE=ON -DMARL_FUZZ=ON \
  -DMARL_ARCH=x86-64 > /dev/null
cmake --build build/asan -j "$jobs"
# The long convergence runs of the value and team learners are left to the Release run above:
# under the sanitizers they take seven minutes and exercise no code that their short tests
# (determinism, save/eval, masks, curves, the command-line round trips) do not. The same holds for
# the kill-and-resume runs of most learners (QMIX's alone takes two minutes there): those of
# tabular TBVI and of centralized policy gradient (an episode replayed, networks and optimizers
# restored) still run under the sanitizers, and the checkpoint readers (every part a learner
# restores, both replay memories included) are fuzzed below.
slow='^(Mixings/TeamLearnerOnRendezvous\.|PolicyGradient\.ReachesTheRendezvousOptimum|'
slow+='TeamQLearner\.TwoStepGame|TeamQLearner\.ConvolutionalUtilities|Dqn\.ReachesTheOptimum|'
slow+='Dqn\.TargetAndLossVariants|Dqn\.CopiesOfTheEnvironment|Nfq\.ReachesTheOptimum|'
slow+='TeamQLearner\.CopiesOfTheEnvironment|PolicyGradient\.CopiesOfTheEnvironment|'
slow+='Nfq\.CopiesOfTheEnvironment|Dqn\.KeepsToTheMasksOnPst|'
slow+='Tbvi\.TabularNearTheOptimumOnTwoUavPst|Tbvi\.NetworkReachesTheOptimumOnGridWorld|'
slow+='TeamQLearner\.ThreeStepReturns|Cli\.VdnWithAStateValue|TeamQLearner\.NonmonotonicGame|'
slow+='Cli\.RewardScalingAndValueNormalisation|Cli\.PolicyGradientFollowsItsEntropySchedule|'
slow+='Cli\.DrqnRemembersTheTMazeCue|Cli\.RecurrentTeamLearnersRememberTheTMazeCue|'
slow+='Cli\.RecurrentActorCriticRemembersTheTMazeCue|Cli\.LambdaReturnsOfFeedForwardUtilities|'
slow+='TeamQLearner\.ValueNormalizationFindsThePublishedPolicies|Cli\.DqnLambdaReturnsReachTheOptimum|'
slow+='Dqn\.ValueNormalisationReachesTheOptimum|Dqn\.ThreeStepReturnsReachTheOptimum|'
slow+='FactoredValueIteration\.MatchesCompiledValueIterationOnTwoUavs|'
slow+='Every/ResumeOf\.KilledRunsEndAsIfNeverStopped/'
# (DQN's PopArt and three-step runs, 58 and 42 s there, are convergence runs: ValueNormalizer
# and the rescaled layers it moves run under them in their unit tests, the n-step windows in
# theirs and in VDN's n-step resume)
# (factored value iteration's three models to 1e-13 take 46 s there: its backups run under them
# in its one-thread-and-three test, the factored policy value in ExactPolicyValue's)
# (DQN's 20,000 steps on PST take 72 s under the sanitizers; its masked greedy and masked
# exploration run there in QNetwork.GreedyActionsOfABatchAreThoseOfOneAtATime and in
# Cli.NoReferenceSolvesNoOptimum's 200 steps of DQN on PST)
# (ctest names a parametrized case '<name>  # GetParam() = ...', hence the space)
# (of the runs with copies of the environment, the actor-critic's stays: its rollout by rounds;
# of the pipelined ones, the actor-critic's resume (a rollout part-way in the checkpoint, the
# acting copies) and QMIX's thread test (the overlap on two threads) stay; of the n-step ones,
# VDN's with copies, its windows in the checkpoint; Weighted QMIX's command-line runs with and
# without the weighting stay, every line of its update (its thread test with PopArt, 74 s, does
# not: the rescaling runs in the mixers' unit test); PopArt's pipelined thread test stays, the
# reward scaler is unit-tested; of the recurrent learners the
# short command-line runs of drqn, the gru actor and the recurrent team learners stay, their
# convergence runs and their thread tests (minutes each under the sanitizers) do not; cw_qmix shares ow_qmix's code but for its
# weight, which its command-line run covers)
slow+='(vi|dqn|dqn_copies|per|tbvi_[a-z_]*|nfq|nfq_copies|factored_vi|vdn|vdn_copies|iql|'
slow+='qmix_per|pg|dqn_pipeline|vdn_pipeline|qmix_pipeline|dqn_n_step|iql_credit|'
slow+='vdn_state_value|ow_qmix_popart|cw_qmix|vdn_reward_scaling_popart|pg_value_norm|drqn|pg_gru|'
slow+='dqn_popart|qmix_gru_popart|vdn_td_lambda) |'
slow+='Resume\.ADamagedCheckpointFallsBackToThePreviousOne|'
slow+='Resume\.AKillDuringACheckpointWriteLosesNothing|'
# The one-thread-and-three runs of value iteration (threaded model building, sweeps and
# evaluation) and pipelined QMIX stay. Network TBVI's (84 s here) and the gru actor's (118 s)
# do not: the sanitizers find memory errors, not races, and the same code runs threaded under
# them in Cli.NetworkRunsAreDeterministic (network replicas on every core's evaluation thread)
# and in the gru actor's command-line runs; the Release run above checks their bytes.
slow+='Every/ThreadsOf\.TheSameBytesOnOneThreadAndOnThree/'
slow+='(dqn|dqn_copies|per|tbvi|tbvi_tabular_pst|tbvi_linear|tbvi_network|nfq|nfq_copies|'
slow+='factored_vi|vdn|vdn_copies|iql|qmix_per|pg|pg_copies|pg_centralized|dqn_pipeline|'
slow+='vdn_pipeline|pg_pipeline|dqn_n_step|iql_credit|vdn_state_value|vdn_reward_scaling_popart|'
slow+='cw_qmix|ow_qmix_popart|dqn_popart|drqn|pg_gru|qmix_gru_popart|vdn_td_lambda) )'
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build/asan --output-on-failure -j "$jobs" -E "$slow"

echo "== Fuzzing the input loaders (config, maps, game, vehicle, model and checkpoint files), 8 s each"
scripts/fuzz.sh build/asan 8
