# TBVI on persistent search and track, tabular and linear (one-hot per UAV variable), two and
# three UAVs, five seeds. With three UAVs a backup averages 10 sampled next states instead of the
# expectation over up to 512 joint outcomes (27 joint actions each). The linear step is 0.05:
# with 1 it diverges (13 features are active in every state).
name: pst_tbvi
base: ../pst_tbvi.yaml
groups:
  - {algorithm.representation: [tabular, linear], algorithm.alpha: [1, 0.05]}
  - {environment.agents: [2, 3], algorithm.samples: [0, 10]}
seeds: 5
slurm: {time: "00:15:00", cpus_per_task: 1, mem: 4G}
