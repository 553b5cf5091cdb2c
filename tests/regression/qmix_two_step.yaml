# QMIX on the two-step game (configs/two_step.yaml): the optimum, 8, on every seed.
name: qmix_two_step
config: ../../configs/two_step.yaml
overrides: []
seeds: [0, 1, 2]
convergence: {key: steps_to_convergence, max_ratio: 1.25}
final: {key: eval_return_mean, band: 0.001}
