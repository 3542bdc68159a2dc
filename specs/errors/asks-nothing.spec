# A goal whose requirement is its own condition holds wherever the robot is: it asks nothing.
map: ../maps/restaurant.map.yaml
---
Robot starts in entrance with false
If you are in kitchen then visit kitchen
Visit room1
