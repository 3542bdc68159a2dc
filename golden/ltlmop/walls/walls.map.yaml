# Made by hindsight import-ltlmop from walls.regions (json layout), 0.01 m per pixel, y flipped (y' = 0.01 * (300 - y))
# others = others_1, others_2
regions:
  - name: west
    points: [[0, 0], [1.5, 0], [1.5, 3], [0, 3]]
  - name: east
    points: [[2.5, 0], [4, 0], [4, 3], [2.5, 3], [2.5, 1.5]]
  - name: others_1
    points: [[1.5, 0], [2, 0], [2, 1], [1.8, 1], [2, 2], [1.8, 3], [1.5, 3]]
  - name: others_2
    points: [[2, 0], [2.5, 0], [2.5, 1.5], [2.5, 3], [2.2, 3], [2, 2], [2.2, 1], [2, 1]]
obstacles:
  - name: wall
    points: [[2, 2], [2.2, 1], [1.8, 1]]
  - name: wall_2
    points: [[1.8, 3], [2.2, 3], [2, 2]]
