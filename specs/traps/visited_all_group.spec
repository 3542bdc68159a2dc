# "you have visited all G" in a condition: each member visited at some time (one memory per member,
# combined), not all of them in one step, which no robot can be (the sentence was vacuous).
map: ../maps/restaurant.map.yaml
actions: [greet]
---
Robot starts in entrance with false
Group dining_rooms is room1, room2, room3
Once you have visited all dining_rooms then do greet from now on
Visit all dining_rooms
Repeatedly visit check_in_desk
