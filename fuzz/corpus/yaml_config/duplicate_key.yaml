# A key given twice: the first value used to win silently.
world:
  size_m: 150
  size_m: 300
