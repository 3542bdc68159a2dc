# Table 5.1, Type 4: a memory set on one condition and reset on another.
map: ../maps/restaurant.map.yaml
sensors: [customer, order]
---
Robot starts in entrance
Environment starts with false
After you have sensed customer then visit room1 until you are sensing order
Once you have sensed order then visit kitchen until you are in kitchen
