time_limit_s: 1
heuristic:
  greedy_startz: 4
