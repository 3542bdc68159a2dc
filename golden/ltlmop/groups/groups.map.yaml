# Made by hindsight import-ltlmop from groups.regions (json layout), 0.01 m per pixel, y flipped (y' = 0.01 * (400 - y))
regions:
  - name: c1
    points: [[0, 2], [2, 2], [2, 4], [0, 4]]
  - name: c2
    points: [[2, 2], [4, 2], [4, 4], [2, 4]]
  - name: c3
    points: [[0, 0], [2, 0], [2, 2], [0, 2]]
  - name: c4
    points: [[2, 0], [4, 0], [4, 2], [2, 2]]
