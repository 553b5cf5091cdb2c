# The joint-action DQN in the Rendezvous scale table where it runs: 25 and 625 joint actions
# (at n = 8, 390,625 exceed its max_joint_actions and marl-run refuses the config).
name: scale_rendezvous_dqn
base: ../scale_rendezvous.yaml
grid:
  environment.agents: [2, 4]
  algorithm.type: [dqn]
seeds: 5
slurm: {time: "00:10:00", cpus_per_task: 1, mem: 1G}
