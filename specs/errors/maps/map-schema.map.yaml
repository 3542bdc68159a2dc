# A misspelt key (did you mean points?) and a point with three coordinates: two errors in one run.
regions:
  - name: porch
    point: [[0, 0], [4, 0], [4, 3], [0, 3]]
  - name: deck
    points: [[4, 0], [8, 0, 1], [8, 3], [4, 3]]
