# Table 5.1's perfect tense outside a memory sentence: "you have sensed X" remembers that X happened.
map: ../maps/restaurant.map.yaml
sensors: [truck]
actions: [wear_tux]
---
Robot starts in entrance with false
Environment starts with false
If you have sensed truck then do wear_tux
If you have visited kitchen then visit room3
Repeatedly visit kitchen
