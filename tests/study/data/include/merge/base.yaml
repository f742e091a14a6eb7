# Included by config_test's merge test.
a: 1
nested:
  x: 1
  y: 2
list: [1, 2, 3]
