# Table 5.1, *4: a memory that resets itself when the requirement is met.
map: ../maps/restaurant.map.yaml
sensors: [order]
---
Robot starts in entrance
Environment starts with false
After each time you have sensed order, go to kitchen
