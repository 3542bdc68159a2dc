# A memory of sensor events in an environment assumption: after each alarm, the all-clear comes.
map: ../maps/restaurant.map.yaml
sensors: [alarm, all_clear]
---
Robot starts in entrance
Environment starts with false
After each time you have sensed alarm, infinitely often sense all_clear
If you are sensing alarm then stay there
Infinitely often sense not alarm
Repeatedly visit kitchen
