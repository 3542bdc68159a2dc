# Two regions called kitchen.
regions:
  - name: kitchen
    points: [[0, 0], [4, 0], [4, 3], [0, 3]]
  - name: hall
    points: [[4, 0], [8, 0], [8, 3], [4, 3]]
  - name: kitchen
    points: [[8, 0], [12, 0], [12, 3], [8, 3]]
