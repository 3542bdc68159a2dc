# 'all G' in a present-tense condition is the conjunction of G's members: the robot would have to be
# in every dining room at once. 'you have visited all dining_rooms' is each of them, at some time.
map: ../maps/restaurant.map.yaml
actions: [greet]
---
Group dining_rooms is room1, room2, room3
If you are in all dining_rooms then do greet
Visit kitchen
