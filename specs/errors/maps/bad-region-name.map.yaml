# Region names become propositions in sentences: 'living room' is two words, 'not' is a keyword.
regions:
  - name: living room
    points: [[0, 0], [4, 0], [4, 3], [0, 3]]
  - name: not
    points: [[4, 0], [8, 0], [8, 3], [4, 3]]
