# The corners of deck are listed out of order, so its boundary is a bow tie crossing at (6, 1.5).
regions:
  - name: porch
    points: [[0, 0], [4, 0], [4, 3], [0, 3]]
  - name: deck
    points: [[4, 0], [8, 3], [8, 0], [4, 3]]
