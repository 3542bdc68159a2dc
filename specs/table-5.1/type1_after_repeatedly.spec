# Table 5.1, Type 1 (liveness): after the condition has happened, the goal repeats forever.
map: ../maps/restaurant.map.yaml
sensors: [customer]
---
Robot starts in entrance
Environment starts with false
After you have sensed customer then visit room1 repeatedly
