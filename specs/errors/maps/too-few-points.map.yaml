# A wall drawn as a line: two points are not a polygon.
regions:
  - name: porch
    points: [[0, 0], [4, 0], [4, 3], [0, 3]]
  - name: wall
    points: [[4, 0], [4, 3]]
