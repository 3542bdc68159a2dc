# Table 5.1, *1: 'only' + condition: the requirement is allowed only after the condition.
map: ../maps/restaurant.map.yaml
sensors: [truck]
actions: [wear_tux]
---
Robot starts in entrance with false
Environment starts with false
Only once you have visited loading_dock then do wear_tux from now on
Only after you have sensed truck then visit loading_dock repeatedly
