# A small cafe, in metres: the robot comes in at the door, serves at the long counter, fetches from
# the galley at the counter's far end, and meets deliveries at the back door behind the galley.
regions:
  - name: door
    points: [[0, 0], [3, 0], [3, 3], [0, 3]]
  - name: counter
    points: [[3, 0], [10, 0], [10, 3], [3, 3]]
  - name: galley
    points: [[10, 0], [13, 0], [13, 3], [10, 3]]
  - name: back_door
    points: [[10, 3], [13, 3], [13, 5], [10, 5]]
