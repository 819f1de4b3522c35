preprocess:
  min_range: 0.2
  voxel_size: 0.05
loop_closure:
  enabled: true
  kernel: dcs:1
  max_candidates: 3
optimizer:
  solver: lm
  max_iterations: 10
