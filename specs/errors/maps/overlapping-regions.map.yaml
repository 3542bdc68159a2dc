# The kitchen reaches one metre into the living room.
regions:
  - name: living
    points: [[0, 0], [5, 0], [5, 4], [0, 4]]
  - name: kitchen
    points: [[4, 0], [8, 0], [8, 4], [4, 4]]
