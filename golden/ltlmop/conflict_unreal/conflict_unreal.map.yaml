# Made by hindsight import-ltlmop from conflict_unreal.regions (json layout), 0.01 m per pixel, y flipped (y' = 0.01 * (100 - y))
regions:
  - name: porch
    points: [[0, 0], [1, 0], [1, 1], [0, 1]]
  - name: kitchen
    points: [[1, 0], [2, 0], [2, 1], [1, 1]]
