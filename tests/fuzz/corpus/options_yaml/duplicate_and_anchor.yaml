weights: &w
  area: 1
  area: 2
planner: *w
