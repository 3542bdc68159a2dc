# Nothing makes the robot greet, so it never does, and "If you are activating greet then visit kitchen"
# never sends it to the kitchen: the goal is met by doing nothing.
map: ../maps/restaurant.map.yaml
actions: [greet]
---
Robot starts in entrance with false
Visit room1
If you are activating greet then visit kitchen
