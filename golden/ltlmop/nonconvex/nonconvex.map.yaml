# Made by hindsight import-ltlmop from nonconvex.regions (json layout), 0.01 m per pixel, y flipped (y' = 0.01 * (300 - y))
# others = others_1, others_2
regions:
  - name: hall
    points: [[1, 1], [2, 1], [2, 2], [3, 2], [3, 3], [1, 3]]
  - name: a
    points: [[3, 2], [4, 2], [4, 3], [3, 3]]
  - name: b
    points: [[1, 0], [2, 0], [2, 1], [1, 1]]
  - name: others_1
    points: [[2, 0], [4, 0], [4, 2], [3, 2], [2, 2], [2, 1]]
  - name: others_2
    points: [[0, 0], [1, 0], [1, 1], [1, 3], [0, 3]]
