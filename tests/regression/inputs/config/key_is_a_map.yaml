optimizer:
  {a: b}: 1
