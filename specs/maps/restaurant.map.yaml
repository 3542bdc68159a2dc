# The restaurant of the thesis, Fig. 5.1 (Example 3), in metres.
# The entrance opens onto the check-in desk, a foyer from which the three dining rooms and the
# kitchen open; the loading dock is behind the kitchen. Neighbouring dining rooms share a door.
regions:
  - name: entrance
    points: [[0, 0], [3, 0], [3, 3], [0, 3]]
  - name: check_in_desk
    points: [[0, 3], [9, 3], [9, 6], [0, 6]]
  - name: loading_dock
    points: [[10, 0], [14, 0], [14, 3], [10, 3]]
  - name: kitchen
    points: [[9, 3], [14, 3], [14, 10], [9, 10]]
  - name: room1
    points: [[0, 6], [3, 6], [3, 10], [0, 10]]
  - name: room2
    points: [[3, 6], [6, 6], [6, 10], [3, 10]]
  - name: room3
    points: [[6, 6], [9, 6], [9, 10], [6, 10]]
