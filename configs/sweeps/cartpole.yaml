# DQN with prioritized replay on CartPole-v1 (configs/cartpole_dqn.yaml), five seeds.
name: cartpole
base: ../cartpole_dqn.yaml
seeds: 5
slurm: {time: "00:20:00", cpus_per_task: 1, mem: 500M}
