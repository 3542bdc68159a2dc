# A flow list that is never closed: the YAML parser stops at the end of the file.
regions:
  - name: porch
    points: [[0, 0], [4, 0], [4, 3], [0, 3]
  - name: deck
    points: [[4, 0], [8, 0], [8, 3], [4, 3]]
