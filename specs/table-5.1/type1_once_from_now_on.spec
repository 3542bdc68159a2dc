# Table 5.1, Type 1 (safety): once the condition has happened, the requirement holds from now on.
map: ../maps/restaurant.map.yaml
sensors: [truck]
actions: [wear_tux]
---
Robot starts in entrance with false
Environment starts with false
Once you have sensed truck then do wear_tux from now on
Repeatedly visit kitchen
