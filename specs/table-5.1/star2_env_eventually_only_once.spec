# Table 5.1, *2 for an assumption (Chapter 5: the grammar serves robot and environment): the truck
# comes once, some time, and never again. m_truck is an environment memory.
map: ../maps/restaurant.map.yaml
sensors: [truck]
actions: [wear_tux]
---
Robot starts in entrance with false
Environment starts with false
Eventually sense truck only once
If you are sensing truck then do wear_tux
Repeatedly visit kitchen
