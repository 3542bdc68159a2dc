# Made by hindsight import-ltlmop from compat.regions (tab layout), the EXPERIMENT CONFIG's Calibration line
regions:
  - name: r1
    points: [[0, 0], [4, 0], [4, 4], [0, 4]]
  - name: r2
    points: [[4, 0], [6, 0], [6, 4], [4, 4]]
  - name: r3
    points: [[6, 0], [8, 0], [8, 4], [6, 4]]
