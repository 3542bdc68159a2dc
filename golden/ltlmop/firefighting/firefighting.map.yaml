# Made by hindsight import-ltlmop from firefighting.regions (json layout), 0.01 m per pixel, y flipped (y' = 0.01 * (400 - y))
regions:
  - name: porch
    points: [[0, 1], [1.4, 1], [1.4, 2], [0, 2]]
  - name: deck
    points: [[1.6, 1], [2.9, 1], [2.9, 2], [1.6, 2]]
  - name: bedroom
    points: [[3, 0], [5, 0], [5, 2], [3, 2]]
  - name: living
    points: [[0, 2], [3, 2], [3, 4], [0, 4]]
  - name: hallway
    points: [[0, 0], [3, 0], [3, 1], [0, 1]]
  - name: kitchen
    points: [[3, 2], [5, 2], [5, 4], [3, 4]]
