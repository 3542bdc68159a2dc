# Made by hindsight import-ltlmop from fastslow_fallback.regions (json layout), 0.01 m per pixel, y flipped (y' = 0.01 * (100 - y))
regions:
  - name: dock
    points: [[0, 0], [1, 0], [1, 1], [0, 1]]
  - name: aisle
    points: [[1, 0], [2, 0], [2, 1], [1, 1]]
  - name: shelf
    points: [[2, 0], [3, 0], [3, 1], [2, 1]]
