# Table 5.1, *5: memories of the condition and of the requirement after it.
map: ../maps/restaurant.map.yaml
sensors: [truck]
---
Robot starts in entrance
Environment starts with false
After the first time you have sensed truck, go to loading_dock
