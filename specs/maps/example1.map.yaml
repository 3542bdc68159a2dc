# The search-and-rescue workspace of the thesis, Example 1 (Fig. 3.1, left), in metres.
# Adjacency as in Section 4.2.2: r0-r2, r1-r2, r2-r3. The safe rooms r0 and r1 open onto the
# corridor r2, and so does the dangerous room r3; r0 and r1 are apart, r3 touches neither.
regions:
  - name: r0
    points: [[0, 0], [2.5, 0], [2.5, 3], [0, 3]]
  - name: r1
    points: [[3.5, 0], [6, 0], [6, 3], [3.5, 3]]
  - name: r2
    points: [[0, 3], [6, 3], [6, 5], [0, 5]]
  - name: r3
    points: [[0, 5], [4, 5], [4, 8], [0, 8]]
